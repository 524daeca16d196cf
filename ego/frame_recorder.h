#pragma once
// A FrameObserver that keeps what a person looks at afterwards: every
// frame's record appended to a length-delimited FrameRecord file (flushed
// per frame), and every picture_every frames the PNGs of pictures.h (the
// interest map of each partner, the fused BEV with the detections, and with
// the record's ground truth when a grader added it).

#include <fstream>
#include <string>

#include "ego/frame_observer.h"

namespace actformer::ego {

struct RecorderOptions {
  std::string record_path;  // empty: no records
  std::string picture_dir;  // empty: no pictures
  int picture_every = 10;   // frames
};

class FrameRecorder final : public FrameObserver {
 public:
  static Result<std::unique_ptr<FrameRecorder>> create(RecorderOptions options);
  void on_frame(const FrameResult& result, config::FrameRecord& record) override;

 private:
  explicit FrameRecorder(RecorderOptions options) : options_(std::move(options)) {}
  void write_pictures(const FrameResult& result, const config::FrameRecord& record) const;
  RecorderOptions options_;
  std::ofstream records_;
};

}  // namespace actformer::ego
