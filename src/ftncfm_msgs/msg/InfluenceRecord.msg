# Everything the FT engine knows about one sample's value (SPEC: Stage 1, Stage 2, weights).
SampleId id
string task
float64 base_score            # Score_base = g_val^T H^-1 g_i (positive = helpful), unitless
bool elite                    # in the top K % of its task by base_score
float64 score_i               # g_test^T g_i (elites only, else 0)
float64 score_contrast        # g_test^T g_contrast (elites only, else 0; the mean over its counterexamples)
float64 delta                 # (score_i - score_contrast) / sigma (refined elites only, else 0)
string counterexample_template  # template used for the counterexample ("" when not elite)
float64 refined_weight        # w_i (= base_score for non-elites)
float64 sampling_probability  # p_i after clipping and the uniform floor; sums to 1 over the set
string worker_id              # influence worker that scored this sample
