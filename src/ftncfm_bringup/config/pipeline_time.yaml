# `make pipeline-time` (scripts/pipeline_time.sh, issue 16's time budget) on top of pipeline.yaml
# (distill.launch overrides:=this file): the 5 % coreset and the full-data policy of the benchmark
# set, every other stage and budget as distill.launch runs them by default. The random subset and the
# closed-loop evaluation are not part of the budget and are left out.
random_subset: false            # not a stage of the coreset's end-to-end time
evaluate: false                 # closed loop: the tables measure it (make tables)
full_data: true                 # trained last, after every coreset stage: alone on the machine
