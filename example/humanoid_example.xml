<!-- motionopt's example character, written for this project (not a copy of any other model).
     About 1.62 m tall, z up, x forward. Arms hang down in the rest pose. Geoms of every kind
     the optimizer samples: sphere (hands, chest), capsule (limbs, pelvis), cylinder
     (abdomen), box (feet) and a mesh (head, meshes/head.obj). Three hinges in one body form
     one spherical joint (PARC's convention); knees and elbows are single hinges. -->
<mujoco model="motionopt_example_humanoid">
  <compiler angle="degree"/>

  <asset>
    <mesh name="head_mesh" file="meshes/head.obj"/>
  </asset>

  <default>
    <default class="limb">
      <geom type="capsule" density="1000"/>
      <joint type="hinge" limited="true" damping="1"/>
    </default>
  </default>

  <worldbody>
    <body name="pelvis" pos="0 0 0.92" childclass="limb">
      <freejoint name="root"/>
      <geom name="pelvis" fromto="0 -0.07 0.02 0 0.07 0.02" size="0.08"/>

      <body name="torso" pos="0 0 0.12">
        <joint name="abdomen_x" axis="1 0 0" range="-45 45"/>
        <joint name="abdomen_y" axis="0 1 0" range="-40 80"/>
        <joint name="abdomen_z" axis="0 0 1" range="-60 60"/>
        <geom name="abdomen" type="cylinder" pos="0 0 0.08" size="0.085 0.06"/>
        <geom name="chest" type="sphere" pos="0 0 0.24" size="0.105"/>

        <body name="head" pos="0 0 0.36">
          <joint name="neck_x" axis="1 0 0" range="-40 40"/>
          <joint name="neck_y" axis="0 1 0" range="-40 50"/>
          <joint name="neck_z" axis="0 0 1" range="-60 60"/>
          <geom name="head" type="mesh" mesh="head_mesh"/>
        </body>

        <body name="right_upper_arm" pos="0 -0.2 0.3">
          <joint name="right_shoulder_x" axis="1 0 0" range="-160 30"/>
          <joint name="right_shoulder_y" axis="0 1 0" range="-160 60"/>
          <joint name="right_shoulder_z" axis="0 0 1" range="-90 90"/>
          <geom name="right_upper_arm" fromto="0 0 -0.03 0 0 -0.24" size="0.042"/>
          <body name="right_lower_arm" pos="0 0 -0.28">
            <joint name="right_elbow" axis="0 1 0" range="-150 0"/>
            <geom name="right_lower_arm" fromto="0 0 -0.03 0 0 -0.2" size="0.038"/>
            <body name="right_hand" pos="0 0 -0.25">
              <geom name="right_hand" type="sphere" size="0.04"/>
            </body>
          </body>
        </body>

        <body name="left_upper_arm" pos="0 0.2 0.3">
          <joint name="left_shoulder_x" axis="1 0 0" range="-30 160"/>
          <joint name="left_shoulder_y" axis="0 1 0" range="-160 60"/>
          <joint name="left_shoulder_z" axis="0 0 1" range="-90 90"/>
          <geom name="left_upper_arm" fromto="0 0 -0.03 0 0 -0.24" size="0.042"/>
          <body name="left_lower_arm" pos="0 0 -0.28">
            <joint name="left_elbow" axis="0 1 0" range="-150 0"/>
            <geom name="left_lower_arm" fromto="0 0 -0.03 0 0 -0.2" size="0.038"/>
            <body name="left_hand" pos="0 0 -0.25">
              <geom name="left_hand" type="sphere" size="0.04"/>
            </body>
          </body>
        </body>
      </body>

      <body name="right_thigh" pos="0 -0.09 -0.04">
        <joint name="right_hip_x" axis="1 0 0" range="-60 30"/>
        <joint name="right_hip_y" axis="0 1 0" range="-130 40"/>
        <joint name="right_hip_z" axis="0 0 1" range="-50 50"/>
        <geom name="right_thigh" fromto="0 0 -0.04 0 0 -0.36" size="0.058"/>
        <body name="right_shin" pos="0 0 -0.42">
          <joint name="right_knee" axis="0 1 0" range="0 150"/>
          <geom name="right_shin" fromto="0 0 -0.03 0 0 -0.35" size="0.05"/>
          <body name="right_foot" pos="0 0 -0.41">
            <joint name="right_ankle_x" axis="1 0 0" range="-30 30"/>
            <joint name="right_ankle_y" axis="0 1 0" range="-50 50"/>
            <joint name="right_ankle_z" axis="0 0 1" range="-30 30"/>
            <geom name="right_foot" type="box" pos="0.05 0 -0.025" size="0.09 0.045 0.025"/>
          </body>
        </body>
      </body>

      <body name="left_thigh" pos="0 0.09 -0.04">
        <joint name="left_hip_x" axis="1 0 0" range="-30 60"/>
        <joint name="left_hip_y" axis="0 1 0" range="-130 40"/>
        <joint name="left_hip_z" axis="0 0 1" range="-50 50"/>
        <geom name="left_thigh" fromto="0 0 -0.04 0 0 -0.36" size="0.058"/>
        <body name="left_shin" pos="0 0 -0.42">
          <joint name="left_knee" axis="0 1 0" range="0 150"/>
          <geom name="left_shin" fromto="0 0 -0.03 0 0 -0.35" size="0.05"/>
          <body name="left_foot" pos="0 0 -0.41">
            <joint name="left_ankle_x" axis="1 0 0" range="-30 30"/>
            <joint name="left_ankle_y" axis="0 1 0" range="-50 50"/>
            <joint name="left_ankle_z" axis="0 0 1" range="-30 30"/>
            <geom name="left_foot" type="box" pos="0.05 0 -0.025" size="0.09 0.045 0.025"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
