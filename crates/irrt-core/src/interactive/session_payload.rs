//! The payload of a saved-session file (docs/session-format.md): label,
//! meta, widths, config, counters, rng, forces, user, sampler, L_near, the
//! tree's columns, the user model, the adaptive meter and I-RRT-Connect's
//! state (version 3), in this order.
//! `session_file` frames it (header, length, checksum); this file says
//! which field goes where, and how older format versions differ.

use super::config::{IrrtConfig, SamplerKind};
use super::labels::NodeStats;
use super::planner::ConnectState;
use super::simulated_user::UserClock;
use super::snapshot::{PlannerState, RngState, SessionSnapshot, UserModelState};
use super::user::UserInput;
use crate::binio::{ByteReader, ByteWriter, ReadResult};

/// Appends the payload of `s` (format `session_file::FORMAT_VERSION`).
pub(super) fn put(w: &mut ByteWriter, s: &SessionSnapshot, label: &str, meta: &str) {
    w.str(label);
    w.str(meta);
    let p = &s.planner;
    let d = p.fa.len();
    let n = p.com.len();
    w.u32(n as u32);
    w.u32(d as u32);
    put_config(w, &p.config);
    w.u64(p.iterations);
    w.u64(p.checks);
    p.counts.iter().for_each(|c| w.u64(*c));
    w.opt_u64(p.goal_node.map(u64::from));
    w.opt_u64(p.user_latency);
    w.bool(p.user_moved);
    put_rng(w, &p.rng);
    w.f64s(&p.fa);
    w.f64s(&p.fr);
    w.f64s(&p.com);
    w.bool(p.has_com);
    w.bool(p.user.is_some());
    w.f64s(p.user.as_ref().map_or(&[][..], |u| &u.q));
    w.f64s(p.user.as_ref().map_or(&[][..], |u| &u.fu));
    w.u64(p.sampler_shots);
    w.f64s(&p.user_trace);
    w.u32s(&p.l_near.iter().map(|x| x.0).collect::<Vec<_>>());
    w.f64s(&p.l_near.iter().map(|x| x.1).collect::<Vec<_>>());
    w.f64s(&p.states);
    w.u32s(&p.parents);
    w.u8s(&p.classes);
    w.u32s(&p.stats.iter().map(|s| s.extensions).collect::<Vec<_>>());
    w.u32s(&p.stats.iter().map(|s| s.collisions).collect::<Vec<_>>());
    w.f32s(&p.stats.iter().map(|s| s.blockage).collect::<Vec<_>>());
    put_user_model(w, s.user.as_ref());
    w.f64s(&p.meter);
    put_connect(w, p.connect.as_ref());
}

/// Version 3: a presence flag, then the sides, the bridge, the user's share
/// owed, the computer's next side, the user's side and its last sample;
/// version 4 adds the computer's random stream.
fn put_connect(w: &mut ByteWriter, c: Option<&ConnectState>) {
    w.bool(c.is_some());
    if let Some(c) = c {
        w.u8s(&c.sides);
        w.opt_u64(c.bridge.map(u64::from));
        w.f64(c.turn);
        w.u8(c.next_side);
        w.u8(c.user_side);
        w.f64s(&c.last_user_sample);
        if let Some(rng) = &c.rng {
            put_rng(w, rng);
        }
    }
}

fn get_connect(r: &mut ByteReader<'_>, version: u32) -> ReadResult<Option<ConnectState>> {
    if !r.bool("goal tree present")? {
        return Ok(None);
    }
    let sides = r.u8s("node sides")?;
    let bridge = get_node_id(r, "bridge node")?;
    Ok(Some(ConnectState {
        sides,
        bridge,
        turn: r.f64("user share owed")?,
        next_side: r.u8("computer's next side")?,
        user_side: r.u8("user's side")?,
        last_user_sample: r.f64s("user's last sample")?,
        rng: if version >= 4 { Some(get_rng(r)?) } else { None },
    }))
}

/// Decodes a payload written in format `version`: label, meta, the snapshot.
pub(super) fn get(payload: &[u8], version: u32) -> ReadResult<(String, String, SessionSnapshot)> {
    let mut r = ByteReader::new(payload);
    let label = r.str("label")?;
    let meta = r.str("meta")?;
    let n = r.u32("state length")? as usize;
    let d = r.u32("dimension")? as usize;
    let config = get_config(&mut r, version)?;
    let iterations = r.u64("iterations")?;
    let checks = r.u64("checks")?;
    let counts = [r.u64("counts")?, r.u64("counts")?, r.u64("counts")?];
    let goal_node = get_node_id(&mut r, "goal node")?;
    let user_latency = r.opt_u64("user latency")?;
    let user_moved = r.bool("user moved")?;
    let rng = get_rng(&mut r)?;
    let (fa, fr, com) = (r.f64s("Fa")?, r.f64s("Fr")?, r.f64s("COM")?);
    let has_com = r.bool("has COM")?;
    let has_user = r.bool("user present")?;
    let (q, fu) = (r.f64s("q_user")?, r.f64s("Fu")?);
    let user = has_user.then_some(UserInput { q, fu });
    let sampler_shots = r.u64("sampler shots")?;
    let user_trace = r.f64s("user path so far")?;
    let (near_ids, near_d) = (r.u32s("L_near ids")?, r.f64s("L_near distances")?);
    if near_ids.len() != near_d.len() {
        return Err("L_near ids and distances differ in length".into());
    }
    let states = r.f64s("node states")?;
    let parents = r.u32s("node parents")?;
    let classes = r.u8s("node classes")?;
    let (ext, col, blk) = (r.u32s("node extensions")?, r.u32s("node collisions")?, r.f32s("node blockage")?);
    if ext.len() != parents.len() || col.len() != parents.len() || blk.len() != parents.len() {
        return Err("label counters do not match the node count".into());
    }
    let stats =
        (0..ext.len()).map(|i| NodeStats { extensions: ext[i], collisions: col[i], blockage: blk[i] }).collect();
    let user_model = get_user_model(&mut r)?;
    let meter = if version >= 2 { r.f64s("user meter")? } else { Vec::new() };
    let connect = if version >= 3 { get_connect(&mut r, version)? } else { None };
    if r.remaining() != 0 {
        return Err(format!("{} bytes left over at offset {}", r.remaining(), r.position()));
    }
    let planner = PlannerState {
        config,
        iterations,
        checks,
        counts,
        goal_node,
        user_latency,
        user_moved,
        rng,
        fa,
        fr,
        com,
        has_com,
        user,
        sampler_shots,
        user_trace,
        l_near: near_ids.into_iter().zip(near_d).collect(),
        states,
        parents,
        classes,
        stats,
        meter,
        connect,
    };
    planner.check(n, d).map_err(|e| e.to_string())?;
    Ok((label, meta, SessionSnapshot { planner, user: user_model }))
}

fn put_config(w: &mut ByteWriter, c: &IrrtConfig) {
    w.str(c.sampler.name());
    w.f64(c.alpha);
    w.u64(c.p as u64);
    w.opt_f64(c.sigma);
    w.opt_f64(c.range);
    w.f64(c.goal_bias);
    w.u32(c.uniform_period_min);
    w.u32(c.uniform_period_max);
    w.f64(c.fa_gain);
    w.opt_f64(c.fa_saturation);
    w.u64(c.seed);
    w.opt_f64(c.sigma_rotation);
    w.u64(c.k as u64);
    w.f64(c.collision_cost);
    w.bool(c.adaptive);
    w.opt_f64(c.fu_unit);
    w.bool(c.connect);
    w.f64(c.authority);
}

fn get_config(r: &mut ByteReader<'_>, version: u32) -> ReadResult<IrrtConfig> {
    let sampler = SamplerKind::from_name(&r.str("sampler")?).map_err(|e| e.to_string())?;
    let mut config = IrrtConfig {
        sampler,
        alpha: r.f64("alpha")?,
        p: usize::try_from(r.u64("p")?).map_err(|_| "p out of range".to_string())?,
        sigma: r.opt_f64("sigma")?,
        range: r.opt_f64("range")?,
        goal_bias: r.f64("goal bias")?,
        uniform_period_min: r.u32("uniform period min")?,
        uniform_period_max: r.u32("uniform period max")?,
        ..IrrtConfig::default()
    };
    if version < 2 {
        r.f64("cs fraction")?; // version 1's fixed uniform share of mag+cs / path+cs
    }
    config.fa_gain = r.f64("Fa gain")?;
    config.fa_saturation = r.opt_f64("Fa saturation")?;
    config.seed = r.u64("seed")?;
    if version >= 2 {
        config.sigma_rotation = r.opt_f64("sigma rotation")?;
        config.k = usize::try_from(r.u64("k")?).map_err(|_| "k out of range".to_string())?;
        config.collision_cost = r.f64("collision cost")?;
        config.adaptive = r.bool("adaptive")?;
        config.fu_unit = r.opt_f64("Fu unit")?;
    }
    if version >= 3 {
        config.connect = r.bool("connect")?;
        config.authority = r.f64("authority")?;
    }
    config.validate().map_err(|e| e.to_string())?;
    Ok(config)
}

/// An optional node id (`opt<u64>` holding a `u32`).
fn get_node_id(r: &mut ByteReader<'_>, what: &str) -> ReadResult<Option<u32>> {
    r.opt_u64(what)?.map(|g| u32::try_from(g).map_err(|_| format!("{what} out of range"))).transpose()
}

fn put_rng(w: &mut ByteWriter, (s, spare): &RngState) {
    s.iter().for_each(|x| w.u64(*x));
    w.opt_f64(*spare);
}

fn get_rng(r: &mut ByteReader<'_>) -> ReadResult<RngState> {
    let s = [r.u64("rng")?, r.u64("rng")?, r.u64("rng")?, r.u64("rng")?];
    Ok((s, r.opt_f64("rng spare normal")?))
}

fn put_clock(w: &mut ByteWriter, c: UserClock) {
    w.u8(match c {
        UserClock::Iterations => 0,
        UserClock::Seconds => 1,
    });
}

fn get_clock(r: &mut ByteReader<'_>) -> ReadResult<UserClock> {
    match r.u8("user clock")? {
        0 => Ok(UserClock::Iterations),
        1 => Ok(UserClock::Seconds),
        v => Err(format!("unknown user clock {v}")),
    }
}

/// Kind 0: a live user (no model); 1: a simulated user on a path; 2: a
/// replayed trace; 3: a simulated user on a path and a leash (kind 1's
/// fields, then the leash, its own clock and the last planner clock, NaN
/// for none).
fn put_user_model(w: &mut ByteWriter, u: Option<&UserModelState>) {
    match u {
        None => w.u8(0),
        Some(UserModelState::Path { path, speed, clock, jitter, fu_horizon, rng, leash, own, last_t }) => {
            w.u8(if leash.is_some() { 3 } else { 1 });
            w.f64s(path);
            w.f64(*speed);
            put_clock(w, *clock);
            w.f64(*jitter);
            w.f64(*fu_horizon);
            put_rng(w, rng);
            if let Some(l) = leash {
                w.f64(*l);
                w.f64(*own);
                w.f64(last_t.unwrap_or(f64::NAN));
            }
        }
        Some(UserModelState::Trace { clock, times, states, fu, cursor }) => {
            w.u8(2);
            put_clock(w, *clock);
            w.f64s(times);
            w.f64s(states);
            w.f64s(fu);
            w.u64(*cursor as u64);
        }
    }
}

fn get_user_model(r: &mut ByteReader<'_>) -> ReadResult<Option<UserModelState>> {
    Ok(match r.u8("user model kind")? {
        0 => None,
        kind @ (1 | 3) => {
            let (path, speed, clock) = (r.f64s("user path")?, r.f64("user speed")?, get_clock(r)?);
            let (jitter, fu_horizon, rng) = (r.f64("user jitter")?, r.f64("user Fu horizon")?, get_rng(r)?);
            let (leash, own, last_t) = if kind == 3 {
                let (l, own, last) =
                    (r.f64("user leash")?, r.f64("user clock time")?, r.f64("user last planner clock")?);
                (Some(l), own, (!last.is_nan()).then_some(last))
            } else {
                (None, 0.0, None)
            };
            Some(UserModelState::Path { path, speed, clock, jitter, fu_horizon, rng, leash, own, last_t })
        }
        2 => Some(UserModelState::Trace {
            clock: get_clock(r)?,
            times: r.f64s("trace times")?,
            states: r.f64s("trace states")?,
            fu: r.f64s("trace Fu")?,
            cursor: usize::try_from(r.u64("trace cursor")?).map_err(|_| "trace cursor out of range".to_string())?,
        }),
        v => return Err(format!("unknown user model kind {v}")),
    })
}
