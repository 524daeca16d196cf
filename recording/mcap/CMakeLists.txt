# The MCAP sink (mcap_writer.h) and the records it writes (mcap_records.h);
# a reader of that output (mcap_reader.h) and the merge of a run's files
# into one (mcap_merge.h). channel_sink.h, the interface the writer
# implements, is actformer_channels'.
actformer_layer(actformer_mcap OWNS recording/mcap
  SOURCES mcap_records.cpp mcap_writer.cpp mcap_reader.cpp mcap_merge.cpp
  USES actformer_channels actformer_core EXTERNAL zlib)
