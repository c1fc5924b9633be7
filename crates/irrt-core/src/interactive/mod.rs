//! The Interactive RRT (I-RRT) of Taïx, Flavigné and Ferré, "Human
//! interaction with Motion Planning Algorithm" (§III–V, Algorithm 2), with
//! the choices of DESIGN.md §1–3.
//!
//! - `metric`: the weighted tangent coordinates all pseudo-forces live in;
//! - `user`: the user state slot written from any thread (§V-A, `Fu`);
//! - `simulated_user`: a user following a path (§VII); `trace_user`: a recorded user replayed;
//! - `sampler`: the paper's samplers (§V-B and §VII); `polyline`: a path and its arc length;
//! - `extend` (in `planner`, shared with RRT's `to-obstacle` mode): extension by ε steps
//!   classified Collision/Obstacle/Reached (§V-D);
//! - `labels`: node labels and the centre-of-mass weights (§V-C, §V-E);
//! - `force`: `Fa`, `Fr` in one unit (§V-A, §VIII's normalisation);
//! - `adaptive`: σ, the uniform share and α set from the measured user (§VII's conclusion);
//! - `planner`: one I-RRT iteration and the loop (Algorithm 2);
//! - `session`: the planner in its own thread, the two loops at once (§III, Fig. 1):
//!   the handle; `session_thread` the thread's loop of commands (iterate, save,
//!   pause, stop), `progress` what it has done (to wait on), `pace` its rate cap;
//! - `snapshot`, `mailbox`, `session_file` (+ `session_payload`): save and resume a session exactly
//!   (docs/session-format.md).

pub mod adaptive;
pub mod config;
pub mod contact_sampler;
pub use crate::planner::extend;
pub mod force;
pub mod labels;
mod mailbox;
pub mod metric;
mod pace;
pub mod planner;
pub mod polyline;
mod progress;
pub mod publish;
pub mod sampler;
pub mod session;
pub mod session_file;
mod session_payload;
mod session_thread;
pub mod simulated_user;
pub mod snapshot;
pub mod trace_user;
pub mod user;

#[cfg(test)]
mod connect_tests;
#[cfg(test)]
mod resume_tests;
#[cfg(test)]
mod tests;

pub use config::{IrrtConfig, SamplerKind};
pub use extend::ExtensionClass;
pub use planner::IrrtPlanner;
pub use progress::ThreadState;
pub use session::{Session, SessionResult};
pub use session_file::SavedSession;
pub use simulated_user::{SimulatedUser, UserClock};
pub use snapshot::{PlannerState, SessionSnapshot, UserModelState};
pub use trace_user::TraceUser;
pub use user::{UserInput, UserSlot};

/// A user the planner steps itself at every iteration (a simulated user, a
/// replayed trace): its input at clock time `t` (iterations or seconds),
/// given the planner's latest `Fa` (which a leashed simulated user feels).
pub trait UserModel: Send {
    fn clock(&self) -> UserClock;
    /// `scale`: the planner's metric (`metric::problem_metric_scale`), in
    /// which jitter and `Fu` are displacements of the robot.
    fn update(&mut self, space: &crate::space::Space, scale: &[f64], t: f64, fa: &[f64], out: &mut UserInput);
    /// The path this user follows, when it is known in advance (the
    /// `path` sampler samples around it).
    fn predefined_path(&self) -> Option<&[f64]> {
        None
    }
    /// Everything needed to continue exactly from here (a saved session).
    fn save(&self) -> UserModelState;
}
