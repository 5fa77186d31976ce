<?xml version="1.0"?>
<!-- Mitsubishi Movemaster EX RV-M1 for the PROLoop simulated cell.

     Lengths in metres, angles in radians (URDF units). The kinematic figures
     and joint speeds are those of the shipped model in native/core/src/rvm1.rs
     (a test there checks that the two agree): shoulder axis 0.300 m
     above the base plate, upper arm 0.250 m, forearm 0.160 m, wrist pitch axis
     to hand flange 0.072 m, standard hand 0.107 m (to the tool centre point,
     link "tcp"). Joint limits are Mitsubishi's published ranges; velocity is
     each joint's top speed (waist 120, shoulder 72, elbow 109, pitch 100,
     roll 163 degrees per second). The shoulder, elbow and pitch axes point
     along -y so that a positive angle lifts the arm, as in the command
     language. Collision shapes are coarse capsules and boxes. -->
<robot name="rv_m1">
  <link name="base">
    <collision><origin xyz="0 0 0.045" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.09"/></geometry></collision>
  </link>
  <link name="body">
    <collision><origin xyz="0 0 0.19" rpy="0 0 0"/><geometry><box size="0.10 0.12 0.20"/></geometry></collision>
  </link>
  <link name="upper_arm">
    <collision><origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.035" length="0.18"/></geometry></collision>
  </link>
  <link name="forearm">
    <collision><origin xyz="0.08 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.03" length="0.10"/></geometry></collision>
  </link>
  <link name="wrist">
    <collision><origin xyz="0.036 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.03" length="0.02"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.05 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.06 0.03"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="waist" type="revolute">
    <parent link="base"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="10" velocity="2.0943951023931953"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="body"/><child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.5235987755982988" upper="1.7453292519943295" effort="10" velocity="1.2566370614359172"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-1.9198621771937625" upper="0.0" effort="10" velocity="1.9024088846738192"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0.16 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10" velocity="1.7453292519943295"/>
  </joint>
  <joint name="roll" type="revolute">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0.072 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10" velocity="2.8448866807507573"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="hand"/><child link="tcp"/>
    <origin xyz="0.107 0 0" rpy="0 0 0"/>
  </joint>
</robot>
