<?xml version="1.0"?>
<!-- The 5-DOF Dynamixel AX-18A arm of the paper (section 2.2, Figure 3), in metres and radians.
     Robot frame: origin at J0 (centre of the rotating base), z up, the arm points along +y at
     J0 = 0; the table surface is 49 mm below the origin.
     Chain: J0 base rotation -> J1 fixed (36 mm above J0) -> J2 shoulder pitch -> J3 elbow pitch
            -> J4 wrist rotation (about the forearm) -> tool_point (between the fingertips);
            J5 is the gripper.
     This file is the only place the arm's geometry is written down; sabci derives the CGA model's
     L_a, L_b, L_2..L_4 from it.

     Where each number comes from (issue 19, item 4):
       J1 = [0, 0, 36] mm         the paper, section 2.2 "Our CGA model": "x1 = [0, 0, 0.036]".
       table 49 mm below J0       the paper, section 3.4 "Process-control BCI": "the robot base is
                                  49 mm above the table".
       home [0, 155.5, 284.3] mm  the paper (section 3.4); not a length: sabci reaches it by IK.
       target [0, 300, -49] mm    the paper (section 3.4); must be reachable: it is.
       J2 12 mm ahead of, 40 mm above J1 (L_a = 12 mm, L_b = 76 mm from J0)
                                  NOT in the paper (Figure 3 names L_a and L_b, gives no values):
                                  an estimate of an AX-18A shoulder bracket's offsets.
       J2-J3 220 mm, J3-tool point 240 mm (100 mm to the wrist rotation, 140 mm on)
                                  NOT in the paper: estimates chosen so that home, the target and
                                  the whole 400 x 400 mm table field lie in the workspace within the
                                  servos' limits. A lab's arm will differ.
       limits +-2.6 rad           the AX-18A's 300 degree range (0-1023 ticks = +-150 deg).
       J2 +-2.00713 rad (115 deg) less than the servo's range: where the upper arm would hit the base
                                  (an estimate, as the lengths).
       J5 0-1 rad                 the gripper's opening (an estimate).
     To use a real arm: measure the offsets and link lengths between the servo axes (mm, with
     callipers), write them here (the joints' origin xyz), and run sabci-cli's robot check-geometry
     on the arm's serial port: it moves to home, the target and the table corners it reaches and prints where
     the effector should be; measure where it is (HACKING.md, "Measuring the arm"). -->
<robot name="ax18a_arm">
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="bracket"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="base_link">
    <visual><origin xyz="0 0 -0.0245"/><geometry><box size="0.08 0.08 0.049"/></geometry><material name="dark"/></visual>
  </link>
  <link name="turntable">
    <visual><origin xyz="0 0 0.018"/><geometry><cylinder radius="0.03" length="0.036"/></geometry><material name="dark"/></visual>
  </link>
  <link name="shoulder_bracket">
    <visual><origin xyz="0 0.006 0.02"/><geometry><box size="0.05 0.032 0.04"/></geometry><material name="bracket"/></visual>
  </link>
  <link name="upper_arm">
    <visual><origin xyz="0 0 0.11"/><geometry><box size="0.036 0.03 0.22"/></geometry><material name="bracket"/></visual>
  </link>
  <link name="forearm">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.036 0.03 0.10"/></geometry><material name="bracket"/></visual>
  </link>
  <link name="wrist">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.04 0.03 0.10"/></geometry><material name="dark"/></visual>
  </link>
  <link name="gripper_finger">
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.02 0.06"/></geometry><material name="bracket"/></visual>
  </link>
  <link name="tool_point"/>

  <joint name="J0" type="revolute">
    <parent link="base_link"/><child link="turntable"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="1.8" velocity="10.0"/>
  </joint>
  <joint name="J1" type="fixed">
    <parent link="turntable"/><child link="shoulder_bracket"/>
    <origin xyz="0 0 0.036" rpy="0 0 0"/>
  </joint>
  <joint name="J2" type="revolute">
    <parent link="shoulder_bracket"/><child link="upper_arm"/>
    <origin xyz="0 0.012 0.040" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-2.00713" upper="2.00713" effort="1.8" velocity="10.0"/>
  </joint>
  <joint name="J3" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 0.220" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-2.6" upper="2.6" effort="1.8" velocity="10.0"/>
  </joint>
  <joint name="J4" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0 0 0.100" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="1.8" velocity="10.0"/>
  </joint>
  <joint name="J5" type="revolute">
    <parent link="wrist"/><child link="gripper_finger"/>
    <origin xyz="0 0.012 0.100" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="1.0" effort="1.8" velocity="10.0"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="wrist"/><child link="tool_point"/>
    <origin xyz="0 0 0.140" rpy="0 0 0"/>
  </joint>
</robot>
