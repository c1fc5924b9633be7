//! `NativeProblem`: a rigid-body problem (space, meshes, start, goal) owned
//! by the core, with batched queries that release the GIL.

use irrt_core::interactive::metric::{metric_log, metric_retract, problem_metric_scale};
use irrt_core::path::{path_length, validate_path};
use irrt_core::rigid_body::{RigidBodySpace, DEFAULT_GOAL_THRESHOLD, DEFAULT_RESOLUTION};
use irrt_core::rng::Rng;
use irrt_core::space::{Bounds, StateSpace};
use irrt_core::{IrrtError, Problem};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::arrays::{defect, flat_states, mesh_from, one_state, BoolArray};
use crate::errors::IntoPyResult;
use crate::path_check::PathCheck;

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeProblem {
    pub(crate) problem: Problem,
    pub(crate) space_name: &'static str,
    robot_triangles: usize,
    env_triangles: usize,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
#[pymethods]
impl NativeProblem {
    #[new]
    #[pyo3(signature = (space, bounds_low, bounds_high, robot_vertices, robot_triangles, env_vertices, env_triangles,
                        start, goal, *, rotation_weight=None, resolution=DEFAULT_RESOLUTION,
                        goal_threshold=DEFAULT_GOAL_THRESHOLD))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        space: &str,
        bounds_low: Vec<f64>,
        bounds_high: Vec<f64>,
        robot_vertices: PyReadonlyArray2<'_, f64>,
        robot_triangles: PyReadonlyArray2<'_, i64>,
        env_vertices: PyReadonlyArray2<'_, f64>,
        env_triangles: PyReadonlyArray2<'_, i64>,
        start: Vec<f64>,
        goal: Vec<f64>,
        rotation_weight: Option<f64>,
        resolution: f64,
        goal_threshold: f64,
    ) -> PyResult<Self> {
        let robot = mesh_from(&robot_vertices, &robot_triangles, "robot").py_err()?;
        let env = mesh_from(&env_vertices, &env_triangles, "environment").py_err()?;
        let kind = RigidBodySpace::from_name(space).py_err()?;
        let (robot_triangles, env_triangles) = (robot.triangles.len(), env.triangles.len());
        let bounds = Bounds { low: bounds_low, high: bounds_high };
        let mut builder = Problem::rigid_body(kind, bounds, robot, env, start, goal)
            .resolution(resolution)
            .goal_threshold(goal_threshold);
        if let Some(w) = rotation_weight {
            builder = builder.rotation_weight(w);
        }
        // Building the trees of a large CAD mesh takes a while: without the GIL.
        let problem = py.detach(|| builder.build()).py_err()?;
        Ok(NativeProblem { problem, space_name: kind.name(), robot_triangles, env_triangles })
    }

    #[getter]
    fn space(&self) -> &'static str {
        self.space_name
    }
    #[getter]
    fn state_len(&self) -> usize {
        self.problem.state_len()
    }
    #[getter]
    fn dimension(&self) -> usize {
        self.problem.si.space.dimension()
    }
    #[getter]
    fn maximum_extent(&self) -> f64 {
        self.problem.si.space.maximum_extent()
    }
    /// The robot's radius about its frame's origin (SE(2): about its z
    /// axis), or None without a robot: I-RRT counts a rotation as angle × it.
    #[getter]
    fn robot_radius(&self) -> Option<f64> {
        self.problem.si.robot_radius()
    }
    #[getter]
    fn longest_valid_segment(&self) -> f64 {
        self.problem.si.longest_valid_segment()
    }
    /// Motion-validation resolution: fraction of each component's extent.
    #[getter]
    fn resolution(&self) -> f64 {
        self.problem.si.resolution()
    }
    /// OMPL's `validSegmentCount` for the motion a→b (at least 1).
    fn segment_count(&self, a: PyReadonlyArray1<'_, f64>, b: PyReadonlyArray1<'_, f64>) -> PyResult<usize> {
        let n = self.problem.state_len();
        let (a, b) = (one_state(&a, n, "a").py_err()?, one_state(&b, n, "b").py_err()?);
        Ok(self.problem.si.segment_count(&a, &b))
    }
    #[getter]
    fn bounds_low(&self) -> Vec<f64> {
        self.problem.si.space.bounds().low.clone()
    }
    #[getter]
    fn bounds_high(&self) -> Vec<f64> {
        self.problem.si.space.bounds().high.clone()
    }
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.problem.start.clone().into_pyarray(py)
    }
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.problem.goal.clone().into_pyarray(py)
    }
    #[getter]
    fn goal_threshold(&self) -> f64 {
        self.problem.goal_threshold
    }
    /// What identifies the problem for saved sessions (docs/session-format.md), as 16 hex digits.
    #[getter]
    fn fingerprint(&self, py: Python<'_>) -> String {
        format!("{:016x}", py.detach(|| self.problem.fingerprint()))
    }
    #[getter]
    fn robot_triangles(&self) -> usize {
        self.robot_triangles
    }
    #[getter]
    fn env_triangles(&self) -> usize {
        self.env_triangles
    }
    /// Validity checks made so far through this problem (all planners).
    #[getter]
    fn checks(&self) -> u64 {
        self.problem.si.checks()
    }

    /// In bounds and collision-free, for each row.
    #[pyo3(signature = (states, threads=None))]
    fn is_valid<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<BoolArray<'py>> {
        let n = self.problem.state_len();
        let flat = flat_states(&states, n, "states").py_err()?;
        let si = &self.problem.si;
        let out = py.detach(|| si.are_valid(&flat, threads));
        Ok(BoolArray(out.into_pyarray(py)))
    }

    /// Collision-free (bounds ignored, not counted), for each row.
    #[pyo3(signature = (states, threads=None))]
    fn is_collision_free<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<BoolArray<'py>> {
        let n = self.problem.state_len();
        let flat = flat_states(&states, n, "states").py_err()?;
        let si = &self.problem.si;
        let out = py.detach(|| si.are_collision_free(&flat, threads));
        Ok(BoolArray(out.into_pyarray(py)))
    }

    /// For each row pair: `from[i]` valid and the motion to `to[i]` valid at
    /// the validation resolution (batched over `threads`, default all cores).
    #[pyo3(signature = (from_states, to_states, threads=None))]
    fn check_motions<'py>(
        &self,
        py: Python<'py>,
        from_states: PyReadonlyArray2<'py, f64>,
        to_states: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<BoolArray<'py>> {
        let n = self.problem.state_len();
        let from = flat_states(&from_states, n, "from_states").py_err()?;
        let to = flat_states(&to_states, n, "to_states").py_err()?;
        let si = &self.problem.si;
        let out = py.detach(|| si.check_motions(&from, &to, threads)).py_err()?;
        Ok(BoolArray(out.into_pyarray(py)))
    }

    /// Whether the motion a→b is valid at the validation resolution.
    fn check_motion(
        &self,
        py: Python<'_>,
        a: PyReadonlyArray1<'_, f64>,
        b: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<bool> {
        let n = self.problem.state_len();
        let (a, b) = (one_state(&a, n, "a").py_err()?, one_state(&b, n, "b").py_err()?);
        let si = &self.problem.si;
        Ok(py.detach(|| si.is_valid(&a) && irrt_core::motion::MotionValidator::new(si).check_motion(si, &a, &b)))
    }

    /// Valid when every state and motion is, else the first defect
    /// (`PathCheck`: index and kind "out_of_bounds", "collision" or "motion").
    fn validate_path(&self, py: Python<'_>, path: PyReadonlyArray2<'_, f64>) -> PyResult<PathCheck> {
        let n = self.problem.state_len();
        let flat = flat_states(&path, n, "path").py_err()?;
        let si = &self.problem.si;
        Ok(PathCheck::of(py.detach(|| validate_path(si, &flat)).err().as_ref().map(defect)))
    }

    fn path_length(&self, path: PyReadonlyArray2<'_, f64>) -> PyResult<f64> {
        let flat = flat_states(&path, self.problem.state_len(), "path").py_err()?;
        Ok(path_length(&self.problem.si, &flat))
    }

    fn distance(&self, a: PyReadonlyArray1<'_, f64>, b: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
        let n = self.problem.state_len();
        let (a, b) = (one_state(&a, n, "a").py_err()?, one_state(&b, n, "b").py_err()?);
        Ok(self.problem.si.space.distance(&a, &b))
    }

    fn interpolate<'py>(
        &self,
        py: Python<'py>,
        a: PyReadonlyArray1<'py, f64>,
        b: PyReadonlyArray1<'py, f64>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.problem.state_len();
        let (a, b) = (one_state(&a, n, "a").py_err()?, one_state(&b, n, "b").py_err()?);
        let mut out = vec![0.0; n];
        self.problem.si.space.interpolate(&a, &b, t, &mut out);
        Ok(out.into_pyarray(py))
    }

    /// The factors from the space's `log` coordinates to metric tangent ones
    /// (`irrt_core::interactive::metric`): 1 for translation, the robot's
    /// radius (without a robot, the distance's weight) for rotation.
    #[getter]
    fn metric_scale(&self) -> Vec<f64> {
        problem_metric_scale(&self.problem.si)
    }

    /// The metric tangent vector at `a` that `metric_retract` takes to `b`
    /// (translation, then rotation × radius; SE(3): in `a`'s body frame).
    fn metric_log<'py>(
        &self,
        py: Python<'py>,
        a: PyReadonlyArray1<'py, f64>,
        b: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.problem.state_len();
        let (a, b) = (one_state(&a, n, "a").py_err()?, one_state(&b, n, "b").py_err()?);
        let space = &self.problem.si.space;
        let mut out = vec![0.0; space.dimension()];
        metric_log(space, &problem_metric_scale(&self.problem.si), &a, &b, &mut out);
        Ok(out.into_pyarray(py))
    }

    /// `a` moved by the metric tangent vector `v` (the exponential map).
    fn metric_retract<'py>(
        &self,
        py: Python<'py>,
        a: PyReadonlyArray1<'py, f64>,
        v: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let space = &self.problem.si.space;
        let a = one_state(&a, self.problem.state_len(), "a").py_err()?;
        let v = one_state(&v, space.dimension(), "v").py_err()?;
        let (mut tmp, mut out) = (vec![0.0; space.dimension()], vec![0.0; a.len()]);
        metric_retract(space, &problem_metric_scale(&self.problem.si), &a, &v, &mut tmp, &mut out);
        Ok(out.into_pyarray(py))
    }

    /// Minimum robot–environment distance per row, with the witness points
    /// (environment frame): `(d, p_robot, p_env)`; touching or intersecting
    /// rows have d = 0 and NaN points (see `penetration`).
    #[pyo3(signature = (states, threads=None))]
    fn separation<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<crate::clearance::SeparationArrays<'py>> {
        let flat = flat_states(&states, self.problem.state_len(), "states").py_err()?;
        crate::clearance::separations(py, &self.problem, &flat, threads)
    }

    /// Per row: free and no closer than `d` to the environment (early exit).
    #[pyo3(signature = (states, d, threads=None))]
    fn clearance_ok<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        d: f64,
        threads: Option<usize>,
    ) -> PyResult<BoolArray<'py>> {
        let flat = flat_states(&states, self.problem.state_len(), "states").py_err()?;
        let out = crate::clearance::clearances_ok(py, &self.problem, &flat, d, threads)?;
        Ok(BoolArray(out.into_pyarray(py)))
    }

    /// Penetration estimate per row: `(depth, direction)`, NaN for free rows
    /// (the sampled translational depth of `irrt_core::collision::distance`).
    #[pyo3(signature = (states, threads=None))]
    fn penetration<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<crate::clearance::PenetrationArrays<'py>> {
        let flat = flat_states(&states, self.problem.state_len(), "states").py_err()?;
        crate::clearance::penetrations(py, &self.problem, &flat, threads)
    }

    /// The contact force per row (`irrt_core::contact`): `(signed_distance,
    /// force)`, (n,) and (n, 3); a spring of `gain` within `band`, saturated.
    #[pyo3(signature = (states, band, gain, saturation))]
    fn contact_force<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        band: f64,
        gain: f64,
        saturation: f64,
    ) -> PyResult<crate::clearance::PenetrationArrays<'py>> {
        let flat = flat_states(&states, self.problem.state_len(), "states").py_err()?;
        crate::clearance::contact_forces(py, &self.problem, &flat, [band, gain, saturation])
    }

    /// This problem with states valid only at clearance ≥ `d` (0: plain).
    fn with_min_clearance(&self, d: f64) -> PyResult<NativeProblem> {
        let problem = crate::clearance::with_clearance(&self.problem, d)?;
        Ok(NativeProblem { problem, ..*self })
    }

    /// The minimum clearance valid states keep (0 unless `with_min_clearance`).
    #[getter]
    fn min_clearance(&self) -> f64 {
        crate::clearance::min_clearance(&self.problem)
    }

    /// `count` uniform states in the bounds (deterministic for a seed).
    fn sample_uniform<'py>(&self, py: Python<'py>, count: usize, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.problem.state_len();
        let mut rng = Rng::seed_from_u64(seed);
        let mut flat = vec![0.0; count * n];
        for s in flat.chunks_exact_mut(n) {
            self.problem.si.space.sample_uniform(&mut rng, s);
        }
        let arr = numpy::ndarray::Array2::from_shape_vec((count, n), flat)
            .map_err(|e| IrrtError::input("count", e.to_string()))
            .py_err()?;
        Ok(arr.into_pyarray(py))
    }
}
