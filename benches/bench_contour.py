"""Benchmark: the 2-axis simple-servo corner run of the UBC master/slave controller.

Compares, in one process run,
  * axislab: the core call ``axislab._core.simulate`` alone, and the whole ``Machine.run``;
  * python-control 0.10: the same loop built with ``control.interconnect`` and simulated with
    ``control.input_output_response`` (on a shorter run: it is slow);
  * a hand-written C loop, ``benches/corner_loop.c``, compiled here with ``gcc -O2``.

A "step" is one slave period ΔT = 0.5 ms of the whole 2-axis machine (both axes measured, filtered,
converted, integrated and recorded). Every timing is the best of several repetitions.

    python benches/bench_contour.py            # full run, well under 2 minutes
    python benches/bench_contour.py --quick    # fewer repetitions, shorter python-control run

Aims: axislab at least 1000x faster than python-control, and the C loop at most 1.5x faster than axislab.
"""

import argparse
import dataclasses
import math
import os
import platform
import shutil
import subprocess
import sys
import time

import numpy as np

from axislab import _core
from axislab.contour import ServoAxis, design_filter
from axislab.contour.machine import Machine, MachineAxis
from axislab.contour.paths import CornerPath
from axislab.contour.controllers import preset
from timing import best_of  # benches/timing.py: the shared timing helper

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BUILD = os.path.join(HERE, "build")

AIM_VS_PYTHON_CONTROL = 1000.0
AIM_C_OVER_AXISLAB = 1.5

# The constants hard-coded in corner_loop.c (checked against axislab's specs below).
C_CONSTANTS = {
    "kp": 33.98971469575208, "a": 0.9014942452054795, "b": -0.33333333333333337,
    "torque_constant": 0.2967, "inertia": 0.9636e-3, "amplifier_gain": 13.6136, "tach_gain": 0.047,
    "encoder_gain": 636.6198, "current_limit": 10.0, "dac_gain": 0.0049, "dac_max_counts": 2048.0,
}




# --------------------------------------------------------------------------------------------- axislab
def build_machine():
    sx = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, name="x")
    sy = dataclasses.replace(sx, name="y")
    f = design_filter(sx, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    # The C loop and the python-control model stop at the traverse, as the thesis's program does.
    m = Machine([MachineAxis(sx, f), MachineAxis(sy, f)], master_period=16e-3, slave_period=0.5e-3, settle_time=0.0)
    path = CornerPath(533, [4, 6, 4] * 40, [1066, 1066])  # legs repeated for a long run
    return m, path, preset("simple_servo")


def core_arguments(m, path, strat):
    """The arguments ``Machine.run`` passes to ``_core.simulate``."""
    a = m.core_arguments(path, strat)
    return a.axes, a.reference, a.velocity, a.config


def check_model(m, specs, config):
    """The simulated model must be the one the C loop and the python-control model hard-code."""
    assert config["substeps"] == 3 and config["method"] == "rk2" and config["criterion"] == "none"
    assert config["slave_period"] == 0.5e-3 and config["settle_time"] == 0.0
    for s in specs:
        for key, value in C_CONSTANTS.items():
            assert s[key] == value, (s["name"], key, s[key], value)
        assert s["dac_quantize"] and s["encoder_resolution"] == 1.0 and s["amplifier_time_constant"] == 0.0
        assert s["feedforward_lag"] == 0.0 and s["disturbance_variable"] is None and s["clamp"] is None


# ----------------------------------------------------------------------------------------------- C loop
def run_c(pos, reps):
    """Compile and run corner_loop.c on the slave reference ``pos``; returns (info dict, positions)."""
    os.makedirs(BUILD, exist_ok=True)
    exe = os.path.join("benches", "build", "corner_loop")
    cmd = ["gcc", "-O2", "-o", exe, os.path.join("benches", "corner_loop.c"), "-lm"]
    subprocess.run(cmd, cwd=ROOT, check=True)
    ref_file = os.path.join(BUILD, "corner_reference.bin")
    out_file = os.path.join(BUILD, "corner_position.bin")
    n = pos.shape[0]
    with open(ref_file, "wb") as fh:
        fh.write(np.int64(n).tobytes())
        fh.write(np.ascontiguousarray(pos, dtype="<f8").tobytes())
    out = subprocess.run([os.path.join(ROOT, exe), ref_file, out_file, str(reps)], cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout
    info = {}
    for line in out.split():
        key, _, value = line.partition("=")
        info[key] = float(value)
    c_pos = np.fromfile(out_file, dtype="<f8").reshape(n, 2)
    return info, c_pos, " ".join(cmd)


# ------------------------------------------------------------------------------------- python-control
def round_half_away(c):
    """``f64::round`` (halves away from zero), as the core and C's round() do; Python's round() is
    half-to-even."""
    r = float(round(c))
    if abs(c - math.trunc(c)) == 0.5:
        r = math.trunc(c) + math.copysign(1.0, c)
    return r


def python_control_system(spec, slave_period, substeps):
    """Both axes of the loop as one ``control.interconnect``: reference inputs ``r_x, r_y``."""
    import control as ct

    Kt, Je, Ka = spec["torque_constant"], spec["inertia"], spec["amplifier_gain"]
    Ktsa, Ke, Imax = spec["tach_gain"], spec["encoder_gain"], spec["current_limit"]
    Kd, cmax = spec["dac_gain"], spec["dac_max_counts"]
    Kp, A, B = spec["kp"], spec["a"], spec["b"]
    h = slave_period / substeps

    def icmd(v, w):
        return min(max((v - Ktsa * w) * Ka, -Imax), Imax)

    def plant_update(t, x, u, params):
        # D/A: saturate, round to whole counts, volts; then Heun's rule over ΔT in `substeps` steps.
        v = round_half_away(min(max(u[0], -cmax), cmax)) * Kd
        w, th = x[0], x[1]
        for _ in range(substeps):
            k1w, k1t = Kt * icmd(v, w) / Je, Ke * w
            w2 = w + h * k1w
            k2w, k2t = Kt * icmd(v, w2) / Je, Ke * w2
            w += 0.5 * h * (k1w + k2w)
            th += 0.5 * h * (k1t + k2t)
        return np.array([w, th, icmd(v, w)])

    def plant_output(t, x, u, params):
        # Encoder (floor, 1 BLU), continuous position and motor current.
        return np.array([math.floor(x[1]), x[1], x[2]])

    systems = []
    for ax in ("x", "y"):
        systems.append(ct.nlsys(plant_update, plant_output, inputs=[f"o_{ax}"],
                                outputs=[f"m_{ax}", f"theta_{ax}", f"I_{ax}"],
                                states=["omega", "theta", "I"], dt=slave_period, name=f"plant_{ax}"))
        systems.append(ct.tf([Kp, -Kp * A], [1.0, B], slave_period, inputs=f"e_{ax}", outputs=f"o_{ax}",
                             name=f"filter_{ax}"))
        systems.append(ct.summing_junction(inputs=[f"r_{ax}", f"-m_{ax}"], output=f"e_{ax}", name=f"sum_{ax}"))
    outputs = [f"{s}_{ax}" for ax in ("x", "y") for s in ("theta", "m", "e", "o", "I")]
    return ct.interconnect(systems, inplist=["r_x", "r_y"], outlist=outputs, outputs=outputs,
                           dt=slave_period, name="corner")


def run_python_control(spec, pos, slave_period, substeps, steps, reps):
    """Simulate the first ``steps`` rows; returns (best time [s], positions (steps, 2), build time [s])."""
    import control as ct

    t0 = time.perf_counter()
    sys_ = python_control_system(spec, slave_period, substeps)
    build = time.perf_counter() - t0
    n = pos.shape[0]
    idx = np.minimum(np.arange(steps) + 1, n - 1)  # row k closes the loop on reference sample k + 1
    U = pos[idx].T.copy()
    T = np.arange(steps) * slave_period
    X0 = np.zeros(sys_.nstates)
    for j, ax in enumerate(("x", "y")):
        X0[sys_.state_labels.index(f"plant_{ax}_theta")] = pos[0, j]
    result = {}

    def once():
        result["r"] = ct.input_output_response(sys_, T, U, X0)

    best = best_of(once, reps)
    y = result["r"].outputs
    theta = np.column_stack([y[sys_.output_labels.index(f"theta_{ax}")] for ax in ("x", "y")])
    return best, theta, build


# ------------------------------------------------------------------------------------------------- main
def versions():
    import control

    gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    return {"python": platform.python_version(), "numpy": np.__version__, "python-control": control.__version__,
            "compiler": gcc}


def cpu_model():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="fewer repetitions and a shorter python-control run")
    args = p.parse_args(argv)
    if shutil.which("gcc") is None:
        sys.exit("gcc is needed to build benches/corner_loop.c")
    reps = 20 if args.quick else 100
    min_time = 0.3 if args.quick else 1.5
    pc_steps = 500 if args.quick else 2000
    pc_reps = 1 if args.quick else 3

    print(f"machine: {cpu_model()}, {os.cpu_count()} logical CPUs")
    print("versions: " + ", ".join(f"{k} {v}" for k, v in versions().items()))

    m, path, strat = build_machine()
    specs, pos, vel, config = core_arguments(m, path, strat)
    check_model(m, specs, config)

    # axislab ---------------------------------------------------------------------------------------
    run = m.run(path, strat)
    n = len(run.time)
    assert run.status == "ok" and n == pos.shape[0], (run.status, n, pos.shape)
    raw = _core.simulate(specs, pos, vel, config)
    assert np.array_equal(raw["position"], run.position)
    print(f"corner run: {n} slave steps of {m.slave_period * 1e3:g} ms ({n * m.slave_period:.3f} s simulated), "
          f"2 axes; final position {run.position[-1].round(4).tolist()} BLU")

    t_core = best_of(lambda: _core.simulate(specs, pos, vel, config), reps, min_time)
    t_run = best_of(lambda: m.run(path, strat), reps, min_time)
    core_sps, run_sps = n / t_core, n / t_run

    # C -----------------------------------------------------------------------------------------------
    c_reps = 50 if args.quick else 300
    info, c_pos, gcc_cmd = run_c(pos, c_reps)
    c_sps, c_alloc_sps = info["steps_per_s_reuse"], info["steps_per_s_alloc"]
    c_final = np.array([info["final_x"], info["final_y"]])
    c_diff_final = np.abs(c_final - run.position[-1]).max()
    c_diff_all = np.abs(c_pos - run.position).max()

    # python-control --------------------------------------------------------------------------------------
    pc_steps = min(pc_steps, n)
    t_pc, pc_pos, pc_build = run_python_control(specs[0], pos, m.slave_period, m.substeps, pc_steps, pc_reps)
    pc_sps = pc_steps / t_pc
    pc_diff = np.abs(pc_pos - run.position[:pc_steps]).max()
    pc_diff_meas = np.abs(np.floor(pc_pos) - np.floor(run.position[:pc_steps])).max()

    # report ------------------------------------------------------------------------------------------
    print()
    print("agreement with axislab's run (positions, BLU):")
    print(f"  C loop         : final |diff| {c_diff_final:.3g}, max |diff| over all {n} steps {c_diff_all:.3g}")
    print(f"  python-control : max |diff| over the first {pc_steps} steps {pc_diff:.3g} "
          f"(measured counts differ by at most {pc_diff_meas:.0f})")
    print()
    rows = [
        ("axislab _core.simulate (core call)", n, core_sps),
        ("axislab Machine.run (whole)", n, run_sps),
        ("C loop, gcc -O2, arrays reused", n, c_sps),
        ("C loop, gcc -O2, arrays malloc'ed per run", n, c_alloc_sps),
        ("python-control interconnect + input_output_response", pc_steps, pc_sps),
    ]
    w = max(len(r[0]) for r in rows)
    print(f"{'implementation':<{w}}  {'steps':>6}  {'steps/s':>10}  {'vs axislab core':>15}")
    print("-" * (w + 37))
    for name, steps, sps in rows:
        print(f"{name:<{w}}  {steps:>6}  {sps:>10.4g}  {sps / core_sps:>14.4g}x")
    print("(steps/s: 2-axis slave periods simulated per second of wall time, best of several repetitions;"
          " 'vs axislab core' = steps/s / core steps/s)")
    print(f"(python-control system construction, not timed above: {pc_build * 1e3:.0f} ms)")
    print()
    print("aims:")
    ok1 = core_sps / pc_sps >= AIM_VS_PYTHON_CONTROL
    ok1r = run_sps / pc_sps >= AIM_VS_PYTHON_CONTROL
    ok2 = c_sps / core_sps <= AIM_C_OVER_AXISLAB
    ok2r = c_sps / run_sps <= AIM_C_OVER_AXISLAB
    print(f"  axislab >= {AIM_VS_PYTHON_CONTROL:g}x python-control : core {core_sps / pc_sps:,.0f}x "
          f"[{'met' if ok1 else 'NOT met'}], Machine.run {run_sps / pc_sps:,.0f}x [{'met' if ok1r else 'NOT met'}]")
    print(f"  C / axislab <= {AIM_C_OVER_AXISLAB:g}           : core {c_sps / core_sps:.2f} "
          f"[{'met' if ok2 else 'NOT met'}], Machine.run {c_sps / run_sps:.2f} [{'met' if ok2r else 'NOT met'}]"
          f"  (against the allocating C variant: core {c_alloc_sps / core_sps:.2f}, "
          f"Machine.run {c_alloc_sps / run_sps:.2f})")
    print()
    print(f"C built with: {gcc_cmd}")


if __name__ == "__main__":
    main()
