"""Benchmark: a 0.5 s step of the hybrid actuator at 500 Hz with the non-linear plant, through the core.

Compares, in one process run,
  * axislab: ``actuators.simulate`` with the full non-linear actuator (20 plant steps per 2 ms sample:
    5 000 plant steps) under appendix iii's controller (aim: under 10 ms);
  * the same with the earlier pure-lag coil (no eddy sections, no particle lag);
  * python-control: the linearised closed loop of eq 48 (which has none of the non-linearities),
    discretised at the same 0.1 ms step and run by ``forced_response`` over the same 0.5 s.

    python benches/bench_actuator.py
"""


import dataclasses

import control
import numpy as np

from axislab.actuators import DigitalController, HybridActuator, linear_model, simulate
from timing import best_of  # benches/timing.py: the shared timing helper




def main():
    act, ctrl = HybridActuator.pasch(), DigitalController(hold_band=3)
    ref = np.full(250, 50.0)
    t_core = best_of(lambda: simulate(act, ctrl, ref), 50)
    # The earlier plant (pure 1 Hz coil lag, no particle lag, drive stopped at full braking), for the
    # cost of the eddy-current coil's two lag-lead sections and the particle lag.
    lag = dataclasses.replace(act, brake=dataclasses.replace(
        act.brake, coil_model="lag", particle_time_constant=0.0, amplifier_voltage=act.brake.rated_voltage))
    t_lag = best_of(lambda: simulate(lag, ctrl, ref), 50)
    cl = control.sample_system(linear_model.closed_loop(act, ctrl), 1e-4, "zoh")
    t = np.arange(5000) * 1e-4
    t_pc = best_of(lambda: control.forced_response(cl, T=t, U=np.full(5000, 50.0)), 10)
    print(f"hybrid actuator, 0.5 s at 500 Hz, 5 000 plant steps: axislab {t_core * 1e3:.3f} ms "
          f"({t_core / 5000 * 1e9:.0f} ns/step, aim < 10 ms: {'met' if t_core < 0.01 else 'NOT met'}); "
          f"python-control linear eq 48 only: {t_pc * 1e3:.2f} ms ({t_pc / t_core:.1f}x); "
          f"pure-lag coil: {t_lag * 1e3:.3f} ms ({t_lag / 5000 * 1e9:.0f} ns/step)")


if __name__ == "__main__":
    main()
