# dtr-record (MCAP recorder). Strict: every key is required, no other key is allowed.
# The command line overrides: --compression, --topics, --exclude, --split-size, --split-duration.
compression: zstd          # chunk compression: none, lz4, zstd
zstd_level: 1              # [1, 19]; 1 keeps up with every topic at full rate on one core
chunk_size_kb: 1024        # uncompressed chunk size that closes a chunk, [4, 1048576]
chunk_max_duration_s: 0.1  # a chunk is written at least this often (what kill -9 can lose: 0.1 s), [0.01, 3600]
history_depth: 4096        # reader history per topic (KEEP_LAST) so bursts are not lost, [1, 1048576]
topics: []                 # allow list of glob patterns (e.g. ["dtr/coach/*"]); empty = every topic
exclude: []                # block list of glob patterns (e.g. ["dtr/laser/scan"])
split_size_mb: 0           # start a new file past this size (MB); 0 = one file
split_duration_s: 0        # start a new file past this duration (s); 0 = one file
discovery_period_s: 0.5    # how often topics outside the topic table are looked for (s)
health_period_s: 0.5       # dtr/health report period (s)
