# `make demo`'s budgets on top of pipeline.yaml (distill.launch overrides:=this file), chosen to end
# on 2 cores in the time docs/pipeline.md states; every other parameter is pipeline.yaml's.
guide_standard_steps: 16000     # the baseline's standard budget; guide = 10 % = 1,600 steps
distill_iterations: 300         # NCFM iteration cap
downstream_max_steps: 3000      # coreset and random subset: the recipe's rule, capped
full_max_steps: 3000            # the full-data policy trained here, same cap (stated in the table)
evaluation_episodes: 5          # per task and policy, development seeds
