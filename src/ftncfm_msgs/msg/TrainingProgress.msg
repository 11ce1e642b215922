# One training step's figures, for rqt_plot / rostopic echo -p.
Header header
string run_name
uint32 step
uint32 total_steps
float32 train_loss            # MSE on the minibatch (normalized action units)
float32 validation_loss       # last validation MSE (NaN until the first evaluation)
float32 learning_rate
float32 samples_per_second
