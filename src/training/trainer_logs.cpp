// Trainer: the run folder's logs -- log.csv (one row per epoch) and the loss and validation-AP
// curves (loss.png, ap.png).
#include <filesystem>
#include <sstream>

#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/training/trainer.h"
#include "pcl_vote3deep/training/training_curves.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;

void Trainer::writeLogs() const {
  std::ostringstream csv;
  const std::size_t n_hidden = net_->numLayers() - 1;
  csv << "epoch,loss,hinge,l1,accuracy,examples,positives,negatives,mined,examples_per_s,"
         "seconds,hnm_seconds,validation_seconds";
  for (std::size_t l = 0; l < n_hidden; ++l) csv << ",sparsity_layer" << l;
  for (std::size_t v = 0; v < validation_.size(); ++v)
    for (const char* col : {"ap_image_moderate", "ap_bev_moderate", "ap_3d_moderate",
                            "ap_image_moderate_loose", "ap_3d_moderate_loose"})
      csv << ",val" << v + 1 << "_" << col;
  csv << "\n";
  for (const EpochRecord& r : history_) {
    csv << r.epoch << "," << r.loss << "," << r.hinge << "," << r.l1 << "," << r.accuracy << ","
        << r.examples << "," << r.positives << "," << r.negatives << "," << r.mined << ","
        << r.examples_per_s << "," << r.seconds << "," << r.hnm_seconds << ","
        << r.validation_seconds;
    for (std::size_t l = 0; l < n_hidden; ++l)
      csv << "," << (l < r.sparsity.size() ? r.sparsity[l] : 0.0);
    for (std::size_t v = 0; v < validation_.size(); ++v) {
      if (v < r.validation.size())
        csv << "," << r.validation[v].ap_image << "," << r.validation[v].ap_bev << ","
            << r.validation[v].ap_3d << "," << r.validation[v].ap_image_loose << ","
            << r.validation[v].ap_3d_loose;
      else
        csv << ",,,,,";
    }
    csv << "\n";
  }
  writeWholeFileAtomic((fs::path(run_dir_) / "log.csv").string(), csv.str());

  // Curves.
  std::vector<CurveSeries> loss(3);
  loss[0] = CurveSeries{"loss", {}, {}, Rgb{0, 0, 0}};
  loss[1] = CurveSeries{"hinge", {}, {}, Rgb{200, 40, 40}};
  loss[2] = CurveSeries{"L1", {}, {}, Rgb{40, 40, 200}};
  for (const EpochRecord& r : history_) {
    for (auto& s : loss) s.x.push_back(r.epoch);
    loss[0].y.push_back(r.loss);
    loss[1].y.push_back(r.hinge);
    loss[2].y.push_back(r.l1);
  }
  if (options_.l1_lambda == 0.0f) loss.pop_back();
  drawCurves(loss, "Training loss (" + options_.class_name + ")", "epoch", "loss per example")
      .savePng((fs::path(run_dir_) / "loss.png").string());
  const Rgb colors[] = {Rgb{0, 110, 0}, Rgb{200, 40, 40}, Rgb{40, 40, 200}, Rgb{150, 100, 0}};
  std::vector<CurveSeries> ap;
  for (std::size_t v = 0; v < validation_.size(); ++v) {
    CurveSeries img{"val" + std::to_string(v + 1) + " 2D", {}, {}, colors[(2 * v) % 4]};
    CurveSeries b3{"val" + std::to_string(v + 1) + " 3D", {}, {}, colors[(2 * v + 1) % 4]};
    for (const EpochRecord& r : history_)
      if (v < r.validation.size()) {
        img.x.push_back(r.epoch);
        img.y.push_back(r.validation[v].ap_image);
        b3.x.push_back(r.epoch);
        b3.y.push_back(r.validation[v].ap_3d);
      }
    ap.push_back(img);
    ap.push_back(b3);
  }
  drawCurves(ap, "Validation AP, moderate (" + options_.class_name + ")", "epoch", "AP %")
      .savePng((fs::path(run_dir_) / "ap.png").string());
}

}  // namespace pcl_vote3deep
