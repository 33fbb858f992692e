"""Inverse-dynamics speed: our CasADi-generated RNEA (C) against pinocchio's C++ RNEA, same run.

Both compute the same torques (checked here to 1e-9 of the largest torque) on the same seeded
random states of one arm. Timed:

- ours, batched: the generated C of ``rnea.map(N)`` (one call, loop in C, design vector p an input),
  with inputs already CasADi matrices, and again converting numpy arrays in and out on each call;
- ours, per call: the generated C of ``rnea`` called once per state from Python (casadi.external);
- pinocchio C++: ``pinocchio::rnea`` in a C++ loop (a small shim compiled with g++ against the
  ``pin`` wheel's libpinocchio, the model built from our exported URDF's joints and inertias);
- pinocchio Python: ``pinocchio.rnea`` called once per state from Python;
- MuJoCo: ``mujoco.mj_inverse`` called once per state from Python on the same exported URDF
  (MuJoCo's URDF importer; armature, damping, limits and contacts off, so ``qfrc_inverse``
  is the rigid-body inverse dynamics; mj_inverse also computes the mass matrix, so it does
  more than an RNEA). Its torques are checked against ours like pinocchio's.

Gravity is the exported URDF's (-9.81 m/s^2 along the world link's z; its ``world_to_base``
joint turns the arm's base so that this is the arm file's gravity), in pinocchio and MuJoCo.

    .venv/bin/python benchmarks/dynamics.py                # panda, 20000 states
    .venv/bin/python benchmarks/dynamics.py --arm tomato7 --n 5000
"""
from __future__ import annotations

import argparse
import ctypes
import hashlib
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from casadi_models import load_arm
from casadi_models.codegen import compile_library, default_cache_dir
from casadi_models.dynamics import build_dynamics
from casadi_models.urdf import write_urdf

SHIM = r"""
#include <chrono>
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
using namespace pinocchio;
// Serial chain: joint k has placement (R row-major 9, p 3) in its parent joint frame, type
// 0 = revolute about z, 1 = prismatic along z, and a body (m, c 3, I about c: xx yy zz xy xz yz).
extern "C" double pin_rnea_bench(int n, const double* placements, const int* types, const double* bodies,
                                 const double* g, long N, const double* Q, const double* V, const double* A,
                                 double* tau, int reps) {
  Model model;
  JointIndex parent = 0;
  for (int k = 0; k < n; ++k) {
    const double* P = placements + 12 * k;
    Eigen::Matrix3d R;
    R << P[0], P[1], P[2], P[3], P[4], P[5], P[6], P[7], P[8];
    SE3 M(R, Eigen::Vector3d(P[9], P[10], P[11]));
    const std::string name = "j" + std::to_string(k);
    parent = types[k] == 0 ? model.addJoint(parent, JointModelRZ(), M, name)
                           : model.addJoint(parent, JointModelPZ(), M, name);
    const double* b = bodies + 10 * k;
    Eigen::Matrix3d I;
    I << b[4], b[7], b[8], b[7], b[5], b[9], b[8], b[9], b[6];
    model.appendBodyToJoint(parent, Inertia(b[0], Eigen::Vector3d(b[1], b[2], b[3]), I), SE3::Identity());
  }
  model.gravity.linear(Eigen::Vector3d(g[0], g[1], g[2]));
  Data data(model);
  auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r)
    for (long k = 0; k < N; ++k) {
      Eigen::Map<const Eigen::VectorXd> q(Q + k * n, n), v(V + k * n, n), a(A + k * n, n);
      rnea(model, data, q, v, a);
      Eigen::Map<Eigen::VectorXd>(tau + k * n, n) = data.tau;
    }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / (double(N) * reps);
}
"""
# pinocchio's CMake config sets these for its users (lib/cmake/pinocchio).
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "NDEBUG")


def pinocchio_shim() -> ctypes.CDLL | None:
    """Compile (once, cached in results/_build/bench_pinocchio) and load the C++ RNEA loop."""
    import cmeel  # the pin wheel's install prefix
    import pinocchio as pin
    prefix = Path(cmeel.__file__).resolve().parent.parent / "cmeel.prefix"
    if not (prefix / "include" / "pinocchio").exists():
        prefix = Path(sys.prefix) / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / \
            "site-packages" / "cmeel.prefix"
    key = hashlib.sha256((SHIM + pin.__version__ + str(prefix)).encode()).hexdigest()[:16]
    lib = default_cache_dir() / "bench_pinocchio" / key / "libpinbench.so"
    if not lib.exists():
        lib.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory() as tmp:
            src = Path(tmp) / "bench.cpp"
            src.write_text(SHIM)
            cmd = ["g++", "-O2", "-fPIC", "-shared", "-std=c++17", *(f"-D{d}" for d in DEFINES),
                   f"-I{prefix / 'include'}", "-I/usr/include/eigen3", str(src), "-o", str(Path(tmp) / "lib.so"),
                   f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}", "-lpinocchio_default"]
            print("compiling the pinocchio C++ shim (once) ...", flush=True)
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"pinocchio C++ shim did not compile (needs g++ and libeigen3-dev):\n{proc.stderr[-1500:]}")
                return None
            os.replace(Path(tmp) / "lib.so", lib)
    dll = ctypes.CDLL(str(lib))
    dp = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
    dll.pin_rnea_bench.argtypes = [ctypes.c_int, dp, np.ctypeslib.ndpointer(np.int32, flags="C_CONTIGUOUS"), dp, dp,
                                   ctypes.c_long, dp, dp, dp, dp, ctypes.c_int]
    dll.pin_rnea_bench.restype = ctypes.c_double
    return dll


def pinocchio_model(arm, p, tmp: Path):
    """pinocchio's model of the exported URDF, gravity the URDF convention (pinocchio's default)."""
    import pinocchio as pin
    model = pin.buildModelFromUrdf(str(write_urdf(arm, tmp / f"{arm.name}.urdf", p)))
    return pin, model


def mujoco_model(arm, p, tmp: Path):
    """MuJoCo's model of the exported URDF for rigid-body inverse dynamics (no armature, damping,
    limits or contacts); None when mujoco is not installed (pyproject's test extra)."""
    try:
        import mujoco
    except ImportError:
        return None, None
    model = mujoco.MjModel.from_xml_path(str(write_urdf(arm, tmp / f"{arm.name}_mj.urdf", p)))
    model.dof_armature[:] = 0.0
    model.dof_damping[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    return mujoco, model


def mujoco_inverse(mujoco, model, data, Q, V, A) -> np.ndarray:
    """qfrc_inverse (k, n) of states Q, V, A by one mj_inverse call each."""
    out = np.empty_like(Q)
    for i in range(len(Q)):
        data.qpos[:], data.qvel[:], data.qacc[:] = Q[i], V[i], A[i]
        mujoco.mj_inverse(model, data)
        out[i] = data.qfrc_inverse
    return out


def shim_arrays(model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    placements, types, bodies = [], [], []
    for k in range(1, model.njoints):
        M, Y = model.jointPlacements[k], model.inertias[k]
        placements.append(np.concatenate([M.rotation.reshape(-1), M.translation]))
        short = model.joints[k].shortname()
        if short not in ("JointModelRZ", "JointModelPZ"):
            raise ValueError(f"shim handles z-axis joints only, got {short}")
        types.append(0 if short == "JointModelRZ" else 1)
        I = Y.inertia
        bodies.append([Y.mass, *Y.lever, I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])
    return (np.ascontiguousarray(placements, float).reshape(-1), np.array(types, np.int32),
            np.ascontiguousarray(bodies, float).reshape(-1))


def generated_rnea(dyn, N: int):
    """The generated C of rnea and rnea.map(N), compiled once and loaded with casadi.external."""
    f = dyn.rnea_fn
    fmap = f.map(f"{f.name()}_map{N}", "serial", N, [3], [])  # a C loop over the states; p shared
    cg = ca.CodeGenerator("rnea.c")
    cg.add(f)
    cg.add(fmap)
    lib = compile_library({"rnea.c": cg.dump()}, "rnea.c", group="dynamics_bench")
    return ca.external(f.name(), str(lib)), ca.external(fmap.name(), str(lib))


def rate(fn, min_time: float = 0.5) -> float:
    """Calls per second of fn() over at least min_time seconds."""
    fn()
    k, t0 = 0, time.perf_counter()
    while True:
        fn()
        k += 1
        dt = time.perf_counter() - t0
        if dt >= min_time:
            return k / dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arm", default="panda")
    ap.add_argument("--n", type=int, default=20000, help="random states")
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--python-calls", type=int, default=2000, help="states for the per-call Python loops")
    args = ap.parse_args()
    arm = load_arm(args.arm)
    dyn = build_dynamics(arm, coriolis=False)
    rng = np.random.default_rng(args.seed)
    lo, hi = arm.joint_limits()
    N, n = args.n, arm.n
    Q = lo + (hi - lo) * rng.random((N, n))
    V, A = rng.uniform(-2, 2, (N, n)), rng.uniform(-5, 5, (N, n))
    p = arm.p0
    single, batched = generated_rnea(dyn, N)
    tau = np.asarray(batched(Q.T, V.T, A.T, p)).T
    # inputs as CasADi matrices once (as the C++ loop gets its arrays), and from numpy per call
    Qd, Vd, Ad, pd = ca.DM(Q.T), ca.DM(V.T), ca.DM(A.T), ca.DM(p)
    rows = [("ours, generated C, batched map", N * rate(lambda: batched(Qd, Vd, Ad, pd))),
            ("ours, batched map, numpy in/out each call", N * rate(lambda: np.asarray(batched(Q.T, V.T, A.T, p))))]
    k = min(args.python_calls, N)
    rows.append(("ours, generated C, one call per state (Python)",
                 k * rate(lambda: [single(Q[i], V[i], A[i], p) for i in range(k)])))
    with tempfile.TemporaryDirectory() as tmp:
        pin, model = pinocchio_model(arm, p, Path(tmp))
        mujoco, mj_model = mujoco_model(arm, p, Path(tmp))
    data = model.createData()
    ref = np.array([pin.rnea(model, data, Q[i], V[i], A[i]) for i in range(N)])
    err = float(np.abs(tau - ref).max() / max(1.0, np.abs(ref).max()))
    shim = pinocchio_shim()
    if shim is not None:
        pl, ty, bo = shim_arrays(model)
        g = np.asarray(model.gravity.linear, float)
        Qc, Vc, Ac = (np.ascontiguousarray(x) for x in (Q, V, A))
        out = np.zeros_like(Qc)
        t_pin = min(shim.pin_rnea_bench(n, pl, ty, bo, g, N, Qc, Vc, Ac, out, 1) for _ in range(5))
        err = max(err, float(np.abs(tau - out).max() / max(1.0, np.abs(out).max())))
        rows.append(("pinocchio C++ loop", 1.0 / t_pin))
    rows.append(("pinocchio Python, one call per state",
                 k * rate(lambda: [pin.rnea(model, data, Q[i], V[i], A[i]) for i in range(k)])))
    err_mj = None
    if mujoco is not None:
        mj_data = mujoco.MjData(mj_model)
        tau_mj = mujoco_inverse(mujoco, mj_model, mj_data, Q, V, A)
        err_mj = float(np.abs(tau - tau_mj).max() / max(1.0, np.abs(tau_mj).max()))
        rows.append(("MuJoCo mj_inverse, one call per state (Python)",
                     k * rate(lambda: mujoco_inverse(mujoco, mj_model, mj_data, Q[:k], V[:k], A[:k]))))
    base = rows[3][1]   # pinocchio C++ (or pinocchio Python without the shim)
    print(f"arm {arm.name} ({n} joints, design {dict(zip(arm.design_names, p.round(6).tolist()))} m), {N} states, seed {args.seed}")
    print(f"largest torque difference ours vs pinocchio: {err:.2e} of the largest torque")
    if err_mj is not None:
        print(f"largest torque difference ours vs MuJoCo mj_inverse: {err_mj:.2e} of the largest torque")
    else:
        print("MuJoCo not installed (pip install -e '.[test]'): its row is left out")
    print(f"{'method':<50} {'evals/s':>14} {'ratio':>8}")
    for name, r in rows:
        print(f"{name:<50} {r:>14,.0f} {r / base:>8.2f}")
    print(f"(ratio: against {'pinocchio C++' if shim is not None else 'pinocchio Python'}; one thread each)")


if __name__ == "__main__":
    main()
