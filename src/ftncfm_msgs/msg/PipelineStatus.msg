# Latched status of one node or of the whole pipeline; the numeric fields plot in rqt_plot.
uint8 IDLE=0
uint8 RUNNING=1
uint8 SUCCEEDED=2
uint8 FAILED=3
uint8 CANCELLED=4
Header header
string node           # node that reports
uint8 state
Progress progress
float32 fraction_done # progress.done / progress.total in [0, 1] (0 when total is unknown)
string message        # human-readable detail; the error text when state == FAILED
