# The MCAP sink (mcap_writer.h) and the records it writes (mcap_records.h).
# channel_sink.h, the interface it implements, is actformer_channels'.
actformer_layer(actformer_mcap OWNS recording/mcap
  SOURCES mcap_records.cpp mcap_writer.cpp
  USES actformer_channels actformer_core EXTERNAL zlib)
