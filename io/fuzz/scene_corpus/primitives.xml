<mujoco model="seed">
  <compiler angle="radian" eulerseq="zyx"/>
  <default><geom type="box"/><default class="r"><geom type="capsule"/></default></default>
  <worldbody>
    <geom type="plane" size="0 0 1"/>
    <geom size="0.2 0.3 0.1" pos="0 0 0.1" euler="0.1 0.2 0.3"/>
    <geom class="r" fromto="0 0 0 1 1 1" size="0.1"/>
    <geom type="ellipsoid" size="0.3 0.2 0.1" xyaxes="0 1 0 -1 0 0"/>
    <geom type="cylinder" size="0.2 0.4" zaxis="1 1 0" contype="0" conaffinity="0"/>
    <body name="b" pos="1 0 0" axisangle="0 0 1 0.5" childclass="r">
      <geom size="0.1 0.2"/>
      <body name="j"><freejoint/><geom type="sphere" size="0.1"/></body>
    </body>
    <frame pos="0 1 0" quat="1 0 0 0"><geom type="sphere" size="0.3"/></frame>
  </worldbody>
  <actuator/>
</mujoco>
</mujoco>
