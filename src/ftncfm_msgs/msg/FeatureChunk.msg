# One chunk of the features of a data set; a full set is chunk_count chunks with the same header.stamp.
Header header
string dataset_id     # checksum of the data set cache the features were computed on
string model_id       # checksum of the model checkpoint that computed them
uint32 chunk_index    # 0-based index of this chunk
uint32 chunk_count    # number of chunks in the full set
uint32 total_samples  # number of samples in the full set
uint32 dimension      # length of every h
FeatureVector[] features
