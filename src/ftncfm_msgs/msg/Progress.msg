# Progress of a long job; embedded in action feedback and in PipelineStatus.
string stage          # current stage name, e.g. "s_val", "scoring", "distill"
uint32 done           # work items finished in this stage
uint32 total          # work items in this stage (0 = unknown)
float32 loss          # current loss or residual of the stage (NaN when not applicable)
float32 eta_seconds   # estimated seconds to the end of the stage (negative = unknown)
