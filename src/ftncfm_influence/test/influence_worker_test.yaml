# Worker settings of the node tests: small blob pieces (several FetchBlob calls per file), fast heartbeats.
blob_piece_bytes: 16384
heartbeat_rate: 10.0
poll_period: 0.2
