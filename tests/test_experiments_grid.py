"""The sweep's bookkeeping: grid expansion, seeds, identity, bad grids."""

from __future__ import annotations

import pytest
from irrt.errors import InputError
from irrt.experiments.grid import Grid, derive_seed, differences, parse_list


def small(**kw) -> Grid:
    base = {
        "samplers": ("mag", "path", "irrt"),
        "sigmas": (0.1, 1.0),
        "speeds": (0.001, 0.01),
        "runs": 3,
    }
    return Grid(**(base | kw))


def test_expansion_covers_every_point_and_run_once():
    grid = small()
    runs = grid.runs_list()
    assert len(runs) == grid.size == 3 * 2 * 2 * 3
    assert len({r.key for r in runs}) == len(runs)
    assert {(r.sampler, r.sigma, r.speed, r.run) for r in runs} == {
        (s, g, v, k)
        for s in grid.samplers
        for g in grid.sigmas
        for v in grid.speeds
        for k in range(3)
    }
    # Run index outermost: a sweep cut short has covered every point about evenly.
    assert [r.run for r in runs[:12]] == [0] * 12
    assert all(
        r.time_limit == grid.time_limit and r.scene == "analysis" and r.user_path == "user"
        for r in runs
    )


def test_seeds_depend_on_the_point_and_run_only():
    grid = small()
    seeds = {r.key: r.seed for r in grid.runs_list()}
    assert len(set(seeds.values())) == len(seeds)  # distinct
    assert all(0 <= s < 2**63 for s in seeds.values())
    # Same seeds whatever the axis order or the other axes' values (not a position in a list).
    other = small(samplers=("irrt", "mag"), sigmas=(1.0, 0.1, 5.0), speeds=(0.01, 0.001), runs=5)
    for r in other.runs_list():
        if r.key in seeds:
            assert r.seed == seeds[r.key]
    # Stable across processes: SHA-256 based, not Python's salted hash().
    assert derive_seed(0, "analysis", "mag", 0.1, 0.001, 0) == seeds["mag|0.1|0.001|0"]
    assert derive_seed(1, "analysis", "mag", 0.1, 0.001, 0) != seeds["mag|0.1|0.001|0"]
    assert derive_seed(0, "slot", "mag", 0.1, 0.001, 0) != seeds["mag|0.1|0.001|0"]


def test_identity_ignores_axis_order_but_not_values():
    a = small()
    b = small(samplers=("irrt", "path", "mag"), sigmas=(1.0, 0.1))
    assert differences(a.identity(), b.identity()) == []
    diff = differences(a.identity(), small(runs=4).identity())
    assert diff == ["runs 3 ≠ 4"]
    assert differences(a.identity(), small(time_limit=5.0).identity())
    assert differences(a.identity(), a.with_scene_hash("x").identity())
    assert Grid.from_json(a.to_json()) == a


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"samplers": ("mag", "nope")}, "--samplers"),
        ({"samplers": ()}, "--samplers"),
        ({"sigmas": ()}, "--sigmas"),
        ({"speeds": ()}, "--speeds"),
        ({"runs": 0}, "--runs"),
        ({"sigmas": (0.1, 0.1)}, "--sigmas"),
        ({"speeds": (-1.0,)}, "--speeds"),
        ({"time_limit": float("nan")}, "--time-limit"),
    ],
)
def test_bad_grids_are_input_errors(kw, field):
    with pytest.raises(InputError) as e:
        small(**kw)
    assert e.value.field == field


def test_parse_list():
    assert parse_list("0.1, 0.5,1", float, "--sigmas") == (0.1, 0.5, 1.0)
    with pytest.raises(InputError, match="empty grid"):
        parse_list(" , ", float, "--sigmas")
    with pytest.raises(InputError, match="not a list of numbers"):
        parse_list("0.1,x", float, "--sigmas")
