<launch>
  <!-- Stage 1 base influence: the coordinator (ScoreInfluence action) and K local workers.
       roslaunch ftncfm_influence influence.launch workers:=2
       then send a goal, e.g.
       rostopic pub -1 /influence_coordinator/score_influence/goal ftncfm_msgs/ScoreInfluenceActionGoal \
         '{goal: {dataset_path: data/dataset.ftds, model_path: data/guide.ckpt}}'
       workers:=0 starts only the coordinator (workers elsewhere: influence_workers.launch). -->
  <arg name="workers" default="2" />
  <arg name="work_root" default="" />
  <arg name="threads" default="1" />
  <node pkg="ftncfm_influence" type="influence_coordinator" name="influence_coordinator"
        output="screen" required="true">
    <rosparam command="load" file="$(find ftncfm_influence)/config/influence_coordinator.yaml" />
    <param name="threads" value="$(arg threads)" />
  </node>
  <include file="$(find ftncfm_influence)/launch/influence_workers.launch">
    <arg name="count" value="$(arg workers)" />
    <arg name="work_root" value="$(arg work_root)" />
    <arg name="threads" value="$(arg threads)" />
  </include>
</launch>
