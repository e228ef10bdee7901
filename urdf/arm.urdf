<?xml version="1.0"?>
<!--
  The variable-recruitment robot-arm rig of the thesis (sec 2.5, 3.2; Fig 2.11, 2.12, 3.2).

  Frame: world = frame link, Z up, origin on the elbow axis. The arm turns about the elbow
  (joint "elbow", axis -Y so that a positive angle lifts the arm; 0 = horizontal).

  Numbers the thesis fixes (derived here from its sec 2.6.1 and 3.2):
    R  = 35.6 mm  lever arm of the tendon pin (arm frame (R, 0, 0));
    L  = 0.46 m   load distance (link "load" at arm frame (L, 0, 0));
    theta_0 = -40 deg: every fiber at its full active length l0 = 17.78 cm (sec 3.2);
    the bundle pulls along a vertical line, so the stroke is x = R (sin theta - sin theta_0):
    4.41 % strain at -25 deg, 14.62 % at +5 deg (sec 2.6.1), and the static bundle tension is
    F = m g L / R at every angle (575.5 N at 4.54 kg, 1149.7 N at 9.07 kg; the thesis rounds
    to 578 N and 1157 N, within 0.65 %).

  How the lower end cap moves: it rides on a vertical guide (prismatic joint "carriage" to
  the frame, coordinate q = cap height minus its height with the arm horizontal). The tendon
  (steel rod) ends in a yoke whose horizontal slot holds the arm's pin: a Scotch yoke, so the
  pin force on the arm is purely vertical and q = R sin theta exactly. URDF is a tree and
  cannot express that loop: `muscles.toml` [yoke] declares it and the testbed adds it as a
  one-axis loop-closure constraint (vertical position of the pin in the slot locked).

  Layout with the arm horizontal (theta = 0, q = 0):
    pin at (R, 0, 0); bundle axis the vertical line x = x_b = 31.5 mm, y = 0 (the middle of
    the pin's travel R cos theta in 27.3 .. 35.6 mm over -40 .. +5 deg);
    lower cap top face (fiber attachment plane) at z = 0.200 m;
    upper cap bottom face (fiber attachment plane) at
    z_u = 0.200 + R sin(-40 deg) + l0 = 0.200 - 0.0228831 + 0.1778 = 0.3549168 m.

  Masses and inertias from the stated dimensions (density: 6061 aluminium 2700 kg/m^3,
  steel 7850 kg/m^3), about each link's centre of mass, axes of the link frame:
    arm: aluminium bar 650 x 25.4 (y) x 86.4 (z) mm from x = -0.15 to +0.50 m:
      m = 3.850448 kg, COM x = 0.175 m: the arm's own unbalanced moment m g x = 6.608 N m,
      the number models/presets/arm_rig.toml holds (arm_mass, arm_com_distance: fitted by
      studies::rig_calibration; the thesis says the bundle lifts "the robot arm and load",
      sec 2.6.2, and states neither); the bar's height follows from that mass at
      aluminium's density. Ixx = m (w^2 + h^2)/12, Iyy = m (len^2 + h^2)/12,
      Izz = m (len^2 + w^2)/12. testbed/tests/arm_weight.rs checks mass, COM and the
      inertia against the preset.
    lower_cap: aluminium disc r = 38.1 mm, t = 25.4 mm: m = 0.312750 kg (the six steel
      crimp fittings and the fibers' own mass are not modelled).
    tendon: steel rod d = 6.35 mm, 165.075 mm long (0.041038 kg) on an aluminium yoke
      block 50.8 x 25.4 x 19.05 mm (0.066368 kg) that forks around the arm;
      m = 0.107406 kg, COM 35.18 mm above the pin.
    counterweight: steel disc r = 38.1 mm on the arm axis at x = -0.12 m, thickness
      3.48 mm, m = 0.124646 kg = (m_lower_cap + m_tendon) R / 0.12: it balances the
      carriage only (whose weight reaches the arm through the pin at R), so the bundle
      carries m g L / R for the load (the thesis's 578 N at 4.54 kg) plus the arm's own
      6.608 N m over R (185.6 N) at every angle, as the FMU's built-in arm does.
    load: steel plates r = 50.8 mm stacked along y on a bolt through the arm axis at x = L
      (COM on the arm axis, so the load torque is m g L cos theta). 4.54 kg here (the
      chapter 3 load); the testbed resets mass and inertia per scenario
      (thickness m / (7850 pi r^2), Iyy = m r^2 / 2, Ixx = Izz = m (3 r^2 + t^2) / 12).

  Joint dynamics (dropped by rapier3d-urdf 0.36, read and applied by the testbed):
    elbow: ball bearings, damping 0.002 N m s/rad, dry friction 0.01 N m (assumed: the thesis
      gives no figure; both are small against the 0.3 .. 41 N m load torque);
    carriage: linear bushing, damping 0.5 N s/m, dry friction 0.5 N (assumed).
  Limits: the elbow's lower stop is theta_0 = -40 deg (the braid is fully extended at the
  bladder's outer diameter 12.7 mm = the mesh's minimum, so the fibers cannot lengthen
  past l0); the upper stop +20 deg (19.7 % strain) is an assumed hard stop above the
  +5 deg target. effort: the largest torque the testbed's arm clamp (used to hold the
  initial pose during warm-up) may apply, 60 N m (> 9.07 kg * g * L = 40.9 N m).
-->
<robot name="hydromuscle_arm_rig">
  <link name="frame">
    <inertial>
      <origin xyz="-0.2 0 -0.2" rpy="0 0 0"/>
      <mass value="25.0"/>
      <inertia ixx="1.0" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="1.0"/>
    </inertial>
    <!-- base plate -->
    <collision>
      <origin xyz="0.05 0 -0.4627" rpy="0 0 0"/>
      <geometry><box size="0.80 0.30 0.0254"/></geometry>
    </collision>
    <!-- upright post, 50.8 mm square extrusion -->
    <collision>
      <origin xyz="-0.30 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.0508 0.0508 0.85"/></geometry>
    </collision>
    <!-- top beam holding the upper manifold end cap -->
    <collision>
      <origin xyz="-0.1 0 0.4057" rpy="0 0 0"/>
      <geometry><box size="0.45 0.0508 0.0508"/></geometry>
    </collision>
    <!-- elbow bearing block behind the arm -->
    <collision>
      <origin xyz="0 -0.03 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.05"/></geometry>
    </collision>
    <!-- arm from the post to the elbow bearing -->
    <collision>
      <origin xyz="-0.15 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.30 0.02 0.03"/></geometry>
    </collision>
  </link>

  <!-- upper manifold end cap: aluminium disc r 38.1 mm, t 25.4 mm; link frame on its
       bottom face (fiber attachment plane), centred on the bundle axis -->
  <link name="upper_cap">
    <inertial>
      <origin xyz="0 0 0.0127" rpy="0 0 0"/>
      <mass value="0.312750"/>
      <inertia ixx="0.000130312" ixy="0" ixz="0" iyy="0.000130312" iyz="0" izz="0.000226996"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0127" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0381" length="0.0254"/></geometry>
    </collision>
  </link>
  <joint name="upper_cap_mount" type="fixed">
    <parent link="frame"/>
    <child link="upper_cap"/>
    <origin xyz="0.0315 0 0.3549168" rpy="0 0 0"/>
  </joint>

  <!-- lower manifold end cap: link frame on its top face (fiber attachment plane) -->
  <link name="lower_cap">
    <inertial>
      <origin xyz="0 0 -0.0127" rpy="0 0 0"/>
      <mass value="0.312750"/>
      <inertia ixx="0.000130312" ixy="0" ixz="0" iyy="0.000130312" iyz="0" izz="0.000226996"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0127" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0381" length="0.0254"/></geometry>
    </collision>
  </link>
  <joint name="carriage" type="prismatic">
    <parent link="frame"/>
    <child link="lower_cap"/>
    <origin xyz="0.0315 0 0.200" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- q = R sin theta spans -22.9 .. +12.2 mm over the elbow's range; the guide's own
         stops lie just outside so that they never fight the yoke -->
    <limit lower="-0.030" upper="0.020" effort="2000" velocity="1.0"/>
    <dynamics damping="0.5" friction="0.5"/>
  </joint>

  <!-- tendon: steel rod + yoke; link frame at the slot centre (pin height) -->
  <link name="tendon">
    <inertial>
      <origin xyz="0 0 0.0351757" rpy="0 0 0"/>
      <mass value="0.107406"/>
      <inertia ixx="0.000313791" ixy="0" ixz="0" iyy="0.000324496" iyz="0" izz="0.0000180476"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0920625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.003175" length="0.165075"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0508 0.0254 0.01905"/></geometry>
    </collision>
  </link>
  <joint name="tendon_mount" type="fixed">
    <parent link="lower_cap"/>
    <child link="tendon"/>
    <origin xyz="0 0 -0.200" rpy="0 0 0"/>
  </joint>

  <!-- arm: link frame on the elbow axis, x along the arm -->
  <link name="arm">
    <inertial>
      <origin xyz="0.175 0 0" rpy="0 0 0"/>
      <mass value="3.850448"/>
      <inertia ixx="0.00260105077" ixy="0" ixz="0" iyy="0.137961909" iyz="0" izz="0.135774884"/>
    </inertial>
    <collision>
      <origin xyz="0.175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.65 0.0254 0.0864"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="frame"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6981317" upper="0.3490659" effort="60" velocity="10"/>
    <dynamics damping="0.002" friction="0.01"/>
  </joint>

  <link name="load">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.54"/>
      <inertia ixx="0.00485430" ixy="0" ixz="0" iyy="0.00585805" iyz="0" izz="0.00485430"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0508" length="0.0713360"/></geometry>
    </collision>
  </link>
  <joint name="load_mount" type="fixed">
    <parent link="arm"/>
    <child link="load"/>
    <origin xyz="0.46 0 0" rpy="0 0 0"/>
  </joint>

  <link name="counterweight">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.124646"/>
      <inertia ixx="4.53603733e-05" ixy="0" ixz="0" iyy="9.04688933e-05" iyz="0" izz="4.53603733e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0381" length="0.0034818"/></geometry>
    </collision>
  </link>
  <joint name="counterweight_mount" type="fixed">
    <parent link="arm"/>
    <child link="counterweight"/>
    <origin xyz="-0.12 0 0" rpy="0 0 0"/>
  </joint>
</robot>
