cmake_minimum_required(VERSION 3.16)
project(ftncfm_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs sensor_msgs actionlib_msgs)

add_message_files(FILES
  SampleId.msg FeatureVector.msg FeatureChunk.msg InfluenceRecord.msg InfluenceRecordArray.msg
  Progress.msg PipelineStatus.msg TrainingProgress.msg DistillProgress.msg
  WorkerHeartbeat.msg ShardResult.msg InfluenceSummary.msg TaskWeightSummary.msg)
add_service_files(FILES RenderCounterexample.srv ListTasks.srv
  RequestShard.srv SubmitShard.srv FetchBlob.srv GetFeatureChunk.srv
  RequestDistillTask.srv SubmitDistillTask.srv)
add_action_files(FILES ScoreInfluence.action Distill.action RecordDemos.action
  TrainPolicy.action ComputeFeatures.action RefineWeights.action IngestBags.action)
generate_messages(DEPENDENCIES std_msgs sensor_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs sensor_msgs actionlib_msgs)
