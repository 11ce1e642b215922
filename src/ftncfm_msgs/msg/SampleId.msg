# Stable identity of one sample from ingest to coreset: which recording, which episode, which step.
string bag        # bag file name (basename) the sample was read from; "synthetic" for coreset samples
uint32 episode    # episode index within that bag (0-based)
uint32 step       # action step within the episode (0-based, at the action rate)
