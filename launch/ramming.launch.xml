<launch>
  <arg name="output" default="runs/ramming" description="bag directory the recorder writes"/>
  <arg name="rams" default="3" description="rams the autopilot runs (0 = until stopped)"/>

  <node pkg="ramming_sim" exec="sim" name="ramming_sim" output="screen">
    <param from="$(find-pkg-share ramming_sim)/config/shirase_ii.yaml"/>
  </node>
  <node pkg="ramming_sim" exec="autopilot" name="autopilot" output="screen">
    <param name="rams" value="$(var rams)"/>
  </node>
  <node pkg="ramming_sim" exec="recorder" name="recorder" output="screen">
    <param name="output" value="$(var output)"/>
  </node>
</launch>
