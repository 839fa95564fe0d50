<mujoco>
  <asset><hfield name="h" nrow="3" ncol="4" size="2 1.5 0.8 0.3" elevation="1 2 3 4 9 1 0 2 5 7 3 8"/></asset>
  <worldbody><geom type="hfield" hfield="h" pos="0.5 -0.2 0.1" euler="0 0 25"/></worldbody>
</mujoco>
