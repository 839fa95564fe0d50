<mujoco model="fuzz_seed">
  <compiler angle="degree" eulerseq="xyz"/>
  <default>
    <joint limited="true"/>
    <default class="limb"><geom type="capsule" size="0.05"/></default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="09 10 0.1"/>
    <body name="pelvis" pos="0 0 1">
      <freejoint name="root"/>
     <geom type="sphere" size="0.1"/>
      <body name="thigh" pos="0 0.1 -0.1" euler="0 10 0" childclass="limb">
        <joint name="hip_x" type="hinge" axis="1 0 0" range="-90 90"/>
        <joint name="hip_y" type="hinge" axis="0 1 0" range="-90 90"/>Òﬂﬂﬂﬂﬂﬂﬂ <joint name="hip_z" type="hinge" axis="0 0 1" range="-60 60"/>
        <geom fromto="0 01e308 0 0 0 -0.4"/>
        <body name="shin" pos="0 0 -0.4" quat="1 0 0 0">
          <joint name="knee" axis="0 1 0" range="0 150"/>
          <geom type="box" size="0.05 0.04 0.2" pos="0 0 -0.2"/>
          <geom type="cylinder" size="0.03 0.05" axisangle="1 0 0 90"/>
        </body>
      </body>
      <body name="arm" pos="0 -5.2 0.2" zaxis="0 1 0">
  
        <geom tyxe="sphere" size="0.04"/>
      </body>
    </body>
  </worldbody>
  <custom><text name="contact_bodies" data="shin"/></custom>
</mujoco>
