#!/usr/bin/env python3
"""MuJoCo figure for the testbed benchmark: a comparable arm rig, timed mj_step at 1 ms.

The rig of `urdf/arm.urdf` in MJCF, built here from the same numbers:
  - an arm on a revolute elbow (limits -40 .. +20 deg, URDF damping) with the 4.54 kg load
    at L = 0.46 m and a counterweight that balances the bare arm;
  - an upper end cap fixed to the frame and a lower end cap on a vertical carriage (slide
    joint), coupled to the elbow by the Scotch yoke q = R sin(theta), R = 35.6 mm (a joint
    equality with the cubic Taylor polynomial R (theta - theta^3 / 6), within 0.2 % of
    R sin(theta) over the elbow's range; MuJoCo's joint coupling is polynomial);
  - six spatial tendons between hexagon sites on the two caps (l0 = 17.78 cm at
    theta_0 = -40 deg, as in the sidecar), each pulled by a `general` actuator with
    first-order activation (a valve's lag) and up to 300 N;
  - a PD controller with feedforward m g L / R that tracks the chapter 2 sine
    (-25 .. +5 deg at 1/4 Hz), set every step.

Prints us per mj_step and x real time for (a) MuJoCo's own loop (mj_step with nstep, fixed
controls) and (b) a Python loop that sets the controls every step, both on one core.
"""

import argparse
import math
import time

import mujoco

R = 0.0356  # lever arm of the yoke, m
L = 0.46  # load position, m
LOAD = 4.54  # kg
L0 = 0.1778  # fiber rest length, m
THETA0 = math.radians(-40.0)
HEX_R = 0.0191  # attachment hexagon radius, m
AXIS_X = 0.0315  # bundle axis x, m
Z_LOWER = 0.05  # lower cap height with the arm horizontal, m
SITE_DZ = 0.01  # sites on the caps' inner faces, m
Z_UPPER = Z_LOWER + R * math.sin(THETA0) + L0 + 2 * SITE_DZ  # fibers at l0 at theta_0
F_MAX = 300.0  # N per fiber actuator
ARM_MASS, ARM_COM = 1.0, 0.20
CW_X = -0.15
CW_MASS = ARM_MASS * ARM_COM / -CW_X  # balances the bare arm


def mjcf() -> str:
    sites_u, sites_l, tendons, actuators = [], [], [], []
    for k in range(6):
        a = math.radians(60.0 * k)
        x, y = HEX_R * math.cos(a), HEX_R * math.sin(a)
        sites_u.append(f'<site name="u{k}" pos="{x:.5f} {y:.5f} {-SITE_DZ}" size="0.002"/>')
        sites_l.append(f'<site name="l{k}" pos="{x:.5f} {y:.5f} {SITE_DZ}" size="0.002"/>')
        tendons.append(
            f'<spatial name="fiber{k}" width="0.00635"><site site="u{k}"/><site site="l{k}"/></spatial>'
        )
        actuators.append(
            f'<general name="unit{k // 2}_fiber{k}" tendon="fiber{k}" dyntype="filter" '
            f'dynprm="0.03" gainprm="{-F_MAX}" ctrllimited="true" ctrlrange="0 1"/>'
        )
    c3 = -R / 6.0
    return f"""
<mujoco model="hydromuscle_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicitfast"/>
  <worldbody>
    <geom name="frame_post" type="box" size="0.02 0.03 0.25" pos="-0.06 0 0.05" contype="0" conaffinity="0"/>
    <body name="upper_cap" pos="{AXIS_X} 0 {Z_UPPER:.6f}">
      <geom type="cylinder" size="0.035 0.01" mass="0.5" contype="0" conaffinity="0"/>
      {''.join(sites_u)}
    </body>
    <body name="lower_cap" pos="{AXIS_X} 0 {Z_LOWER}">
      <joint name="carriage" type="slide" axis="0 0 1" range="-0.030 0.020" damping="5"/>
      <geom type="cylinder" size="0.035 0.01" mass="0.4" contype="0" conaffinity="0"/>
      <geom name="tendon_rod" type="capsule" fromto="0 0 0 0 0 -0.04" size="0.004" mass="0.1" contype="0" conaffinity="0"/>
      {''.join(sites_l)}
    </body>
    <body name="arm">
      <joint name="elbow" type="hinge" axis="0 -1 0" range="{THETA0:.6f} 0.3490659" damping="0.1"/>
      <geom name="arm_bar" type="box" size="0.26 0.0127 0.0127" pos="{ARM_COM} 0 0" mass="{ARM_MASS}" contype="0" conaffinity="0"/>
      <geom name="load" type="cylinder" size="0.0508 0.0357" pos="{L} 0 0" euler="1.5708 0 0" mass="{LOAD}" contype="0" conaffinity="0"/>
      <geom name="counterweight" type="box" size="0.03 0.03 0.03" pos="{CW_X} 0 0" mass="{CW_MASS:.5f}" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <equality>
    <joint joint1="carriage" joint2="elbow" polycoef="0 {R} 0 {c3:.8f} 0" solref="0.002 1"/>
  </equality>
  <tendon>{''.join(tendons)}</tendon>
  <actuator>{''.join(actuators)}</actuator>
</mujoco>
"""


def reference(t: float) -> float:
    """The chapter 2 lift: -25 .. +5 deg at 1/4 Hz, rad."""
    return math.radians(-10.0) + math.radians(15.0) * math.sin(2.0 * math.pi * 0.25 * t)


def controls(theta: float, rate: float, t: float) -> float:
    # static tension m g L / R (the yoke's lever R cos(theta) and the load's L cos(theta))
    ff = LOAD * 9.81 * L / R / (6.0 * F_MAX)
    return min(1.0, max(0.0, ff + 3.0 * (reference(t) - theta) - 0.1 * rate))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000, help="timed steps (after as many warm-up steps)")
    args = ap.parse_args()
    m = mujoco.MjModel.from_xml_string(mjcf())
    d = mujoco.MjData(m)
    elbow = m.joint("elbow").qposadr[0]
    elbow_dof = m.joint("elbow").dofadr[0]
    rms = [0.0]
    carriage = m.joint("carriage").qposadr[0]
    d.qpos[elbow] = math.radians(-25.0)
    d.qpos[carriage] = R * math.sin(math.radians(-25.0))
    mujoco.mj_forward(m, d)
    chords = [d.ten_length[k] for k in range(6)]
    strain = 1.0 - sum(chords) / 6.0 / L0
    dt = m.opt.timestep
    n = args.steps

    # (b) Python loop, controls every step (warm-up then timed)
    def python_loop(steps: int) -> tuple[float, float]:
        t0, c0 = time.perf_counter(), time.process_time()
        err2 = 0.0
        for _ in range(steps):
            theta = d.qpos[elbow]
            d.ctrl[:] = controls(theta, d.qvel[elbow_dof], d.time)
            mujoco.mj_step(m, d)
            err2 += (reference(d.time) - d.qpos[elbow]) ** 2
        rms[0] = math.degrees(math.sqrt(err2 / steps))
        return time.perf_counter() - t0, time.process_time() - c0

    python_loop(n)
    wall_py, cpu_py = python_loop(n)
    theta_end = math.degrees(d.qpos[elbow])
    yoke = abs(d.qpos[carriage] - R * math.sin(d.qpos[elbow]))

    # (a) MuJoCo's own loop, fixed controls
    mujoco.mj_step(m, d, nstep=n)
    t0, c0 = time.perf_counter(), time.process_time()
    mujoco.mj_step(m, d, nstep=n)
    wall_c, cpu_c = time.perf_counter() - t0, time.process_time() - c0

    print(
        f"mujoco {mujoco.__version__}: arm + load + counterweight, carriage on a yoke equality, "
        f"6 spatial tendons with general actuators, dt = {dt * 1e3:.3f} ms, one core"
    )
    print(f"  bundle strain at -25 deg: {100 * strain:.2f} % (the rig: 4.41 %)")
    for label, wall, cpu in [
        ("mj_step (nstep loop in C):    ", wall_c, cpu_c),
        ("mj_step + Python control/step:", wall_py, cpu_py),
    ]:
        per = wall / n
        print(
            f"{label} {1e6 * per:8.2f} us wall ({1 / per:9.0f} steps/s, {dt / per:7.1f}x real time), "
            f"{1e6 * cpu / n:8.2f} us CPU"
        )
    print(
        f"  PD tracking of the -25 .. +5 deg sine over the timed Python loop: RMS error "
        f"{rms[0]:.2f} deg, angle at its end {theta_end:.2f} deg, yoke residual {1e3 * yoke:.3f} mm"
    )


if __name__ == "__main__":
    main()
