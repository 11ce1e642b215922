# feature_node parameters (private namespace).
chunk_size: 256     # samples per FeatureChunk, also the batch of one features() call (goal: chunk_size)
threads: 1          # torch threads
queue_size: 1000    # chunks queued per ~features subscriber before the oldest are dropped (a slow
                    # subscriber then fetches the missing ones through ~get_feature_chunk)
