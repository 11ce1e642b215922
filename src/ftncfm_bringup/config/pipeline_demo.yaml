# `make demo`'s budgets on top of pipeline.yaml (distill.launch overrides:=this file), chosen so the
# demo ends in about 15 minutes after the build on 2 cores (measured 883 s; each budget and why in
# docs/pipeline.md, "make demo"); every other parameter is pipeline.yaml's.
record_episodes_per_task: 20    # 9 tasks x 20 expert episodes
ratio: 0.2                      # |D_synth| / |D_real|: 910 synthetic samples (0.05 = ~28 per task)
guide_standard_steps: 6000      # the demo's standard budget; guide = 10 % = 600 steps
distill_iterations: 300         # NCFM iteration cap (~0.57 s each at 910 synthetic samples)
downstream_max_steps: 1200      # coreset and random subset: the recipe's rule, capped
full_max_steps: 1200            # the full-data policy trained here, same cap (stated in the table)
evaluation_episodes: 5          # per task and policy, development seeds
