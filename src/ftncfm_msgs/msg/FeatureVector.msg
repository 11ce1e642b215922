# The feature h = Phi(V, L, S, A) = [e ; normalized A] of one sample.
SampleId id
string task       # task class (instruction template) the sample belongs to
float32[] h       # feature vector, length = feature dimension (unitless)
