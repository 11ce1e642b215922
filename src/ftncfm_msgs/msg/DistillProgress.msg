# distill_node: one NCFM iteration, for rqt_plot (`rostopic echo -p /distill_node/distill_progress`).
Header header
string run_name
uint32 iteration            # iterations done
uint32 max_iterations
float64 loss                # characteristic-function loss, mean over tasks (unitless)
float64 frequency_norm_mean # psi's frequencies: mean of ||t_k|| over the K frequencies
float64 frequency_norm_std  #   and their std
float64 synthetic_lr        # the scheduled rates of the iteration
float64 psi_lr
float64 eta_seconds         # to the iteration cap at the current pace; < 0 unknown
