<launch>
  <arg name="output" default="runs/ramming.mcap" description="MCAP bag the recorder writes"/>

  <node pkg="ramming_sim" exec="sim" name="sim" output="screen">
    <param from="$(find-pkg-share ramming_sim)/config/shirase_ii.yaml"/>
  </node>
  <node pkg="ramming_sim" exec="autopilot" name="autopilot" output="screen"/>
  <node pkg="ramming_sim" exec="recorder" name="recorder" output="screen">
    <param name="output" value="$(var output)"/>
  </node>
</launch>
