#include "tools/sim/sim_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "wbc/errors.h"

namespace wbcd::sim {
namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double Rms(double sum_sq, std::int64_t n) {
  return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
}

}  // namespace

SimReport::SimReport(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  const std::string path = dir_ + "/timeseries.csv";
  csv_ = std::fopen(path.c_str(), "w");
  if (csv_ == nullptr) throw wbc::ConfigError(path + ": cannot open for writing");
  std::fputs(
      "t,com_x_des,com_y_des,com_z_des,com_x,com_y,com_z,roll,pitch,yaw,"
      "wheel_lf_des,wheel_rf_des,wheel_lh_des,wheel_rh_des,wheel_lf,wheel_rf,wheel_lh,wheel_rh,"
      "ee_x_des,ee_y_des,ee_z_des,ee_x,ee_y,ee_z,fn_lf,fn_rf,fn_lh,fn_rh,"
      "controller_status,qp_status,qp_iterations,qp_time_us\n",
      csv_);
}

SimReport::~SimReport() {
  if (csv_ != nullptr) std::fclose(csv_);
}

void SimReport::Add(const TickRecord& r) {
  std::fprintf(csv_, "%.4f", r.t_s);
  const auto put3 = [this](const Eigen::Vector3d& v) {
    std::fprintf(csv_, ",%.7g,%.7g,%.7g", v.x(), v.y(), v.z());
  };
  const auto put4 = [this](const Eigen::Vector4d& v) {
    for (int i = 0; i < 4; ++i) std::fprintf(csv_, ",%.7g", v(i));
  };
  put3(r.p_WG_ref);
  put3(r.p_WG);
  put3(r.rpy);
  put4(r.q_wheel_ref);
  put4(r.q_wheel);
  put3(r.p_WE_ref);
  put3(r.p_WE);
  for (double f : r.normal_force_n) std::fprintf(csv_, ",%.6g", f);
  std::fprintf(csv_, ",%s,%s,%d,%.3f\n", wbc::ToString(r.status), wbc::qp::ToString(r.qp_status),
               r.qp_iterations, r.qp_time_s * 1e6);

  ++n_;
  const Eigen::Vector3d e = r.p_WG - r.p_WG_ref;
  sum_ex2_ += e.x() * e.x();
  sum_ez2_ += e.z() * e.z();
  com_max_err_ = std::max(com_max_err_, e.norm());
  sum_wheel2_ += (r.q_wheel - r.q_wheel_ref).squaredNorm() / 4.0;
  sum_ee2_ += (r.p_WE - r.p_WE_ref).squaredNorm();
  pitch_max_ = std::max(pitch_max_, std::abs(r.rpy.y()));
  tilt_max_ = std::max(tilt_max_, r.tilt_rad);
  if (r.qp_status != wbc::qp::QpStatus::kOptimal) ++qp_failures_;
  if (r.status != wbc::ControllerStatus::kOk) ++controller_failures_;
  if (r.wheels_in_contact < kNumWheels) ++contact_lost_ticks_;
  qp_iterations_max_ = std::max(qp_iterations_max_, r.qp_iterations);
  if (r.tilt_rad > kFallTiltRad || r.base_z_m < kFallBaseHeightM) fell_ = true;
  tick_us_.push_back(r.tick_s * 1e6);
  tick_sum_s_ += r.tick_s;
}

std::string SimReport::Finish(double sim_s, double wall_s, std::int64_t torque_clamps,
                              const std::string& scenario) {
  std::fclose(csv_);
  csv_ = nullptr;
  nlohmann::json j;
  j["scenario"] = scenario;
  j["sim_time_s"] = sim_s;
  j["ticks"] = n_;
  j["com_x_rms_m"] = Rms(sum_ex2_, n_);
  j["com_z_rms_m"] = Rms(sum_ez2_, n_);
  j["com_max_err_m"] = com_max_err_;
  j["wheel_rms_rad"] = Rms(sum_wheel2_, n_);
  j["ee_pos_rms_m"] = Rms(sum_ee2_, n_);
  j["base_pitch_max_rad"] = pitch_max_;
  j["base_tilt_max_rad"] = tilt_max_;
  j["qp_failures"] = qp_failures_;
  j["controller_failures"] = controller_failures_;
  j["contact_lost_ticks"] = contact_lost_ticks_;
  j["qp_iterations_max"] = qp_iterations_max_;
  j["torque_limit_violations"] = torque_clamps;
  j["tick_us_p50"] = Percentile(tick_us_, 0.50);
  j["tick_us_p99"] = Percentile(tick_us_, 0.99);
  // Physics + controller only (read, Update, write); the run's wall time includes the logging.
  j["realtime_factor"] = tick_sum_s_ > 0.0 ? sim_s / tick_sum_s_ : 0.0;
  j["realtime_factor_with_logging"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  j["fell"] = fell_;
  const std::string text = j.dump(2) + "\n";
  std::ofstream(dir_ + "/summary.json") << text;
  WritePlots();
  return text;
}

void SimReport::WritePlots() const {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::fprintf(stderr, "wbcd-sim: warning: gnuplot not found, no plots written\n");
    return;
  }
  const std::string script = dir_ + "/plots.gp";
  {
    std::ofstream gp(script);
    gp << "set datafile separator ','\n"
          "set terminal pngcairo size 900,500\n"
          "set grid\nset xlabel 't [s]'\n"
          "data = '"
       << dir_ << "/timeseries.csv'\n"
       << "set output '" << dir_ << "/com_x.png'\nset ylabel 'CoM x [m]'\n"
       << "plot data using 1:(column('com_x_des')) with lines title 'desired', "
          "data using 1:(column('com_x')) with lines title 'actual'\n"
       << "set output '" << dir_ << "/com_z.png'\nset ylabel 'CoM z [m]'\n"
       << "plot data using 1:(column('com_z_des')) with lines title 'desired', "
          "data using 1:(column('com_z')) with lines title 'actual'\n"
       << "set output '" << dir_ << "/wheel_error.png'\nset ylabel 'wheel angle error [rad]'\n"
       << "plot for [w in 'lf rf lh rh'] data using 1:(column('wheel_'.w) - "
          "column('wheel_'.w.'_des')) with lines title w\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "wbcd-sim: warning: gnuplot failed on %s\n", script.c_str());
  }
}

}  // namespace wbcd::sim
