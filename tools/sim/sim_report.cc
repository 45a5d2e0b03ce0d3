#include "tools/sim/sim_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim_backend/world_objects.h"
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

// Only the end-effector sums (the contact span's, known once the run has ended).
void AddEe(const EeTick& e, ErrorSums* s) {
  ++s->n;
  s->ee_pos2 += e.pos2;
  s->ee_rot2 += e.rot2;
}

nlohmann::json ErrorsJson(const ErrorSums& s) {
  return {{"ticks", s.n},
          {"com_rms_m", Rms(s.com2, s.n)},
          {"com_x_rms_m", Rms(s.com_x2, s.n)},
          {"com_z_rms_m", Rms(s.com_z2, s.n)},
          {"wheel_rms_rad", Rms(s.wheel2, s.n)},
          {"ee_pos_rms_m", Rms(s.ee_pos2, s.n)},
          {"ee_rot_rms_rad", Rms(s.ee_rot2, s.n)}};
}

// The value of `metric` in the summary: a top-level key or `phases.NAME.KEY`; null when absent
// or null (a run that fell before the phase, a wall metric of a door run).
nlohmann::json MetricValue(const nlohmann::json& summary, const std::string& metric) {
  const nlohmann::json* node = &summary;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = metric.find('.', begin);
    const std::string part = metric.substr(begin, dot == std::string::npos ? dot : dot - begin);
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  return node->is_number() ? *node : nlohmann::json(nullptr);
}

// summary.json's `targets`: each target with its value and whether it is met (a missing value
// is not), in MissionTargets' order.
nlohmann::json JudgeTargets(const nlohmann::json& summary, const std::string& mission,
                            bool* all_met) {
  nlohmann::json out = nlohmann::json::array();
  *all_met = true;
  for (const MissionTarget& t : MissionTargets(mission)) {
    const nlohmann::json value = MetricValue(summary, t.metric);
    bool met = false;
    if (value.is_number()) {
      const double v = value.get<double>();
      const std::string op = t.op;
      met = op == "<=" ? v <= t.limit : op == ">=" ? v >= t.limit : v == t.limit;
    }
    *all_met = *all_met && met;
    out.push_back(
        {{"metric", t.metric}, {"op", t.op}, {"limit", t.limit}, {"value", value}, {"met", met}});
  }
  return out;
}

}  // namespace

std::vector<MissionTarget> MissionTargets(const std::string& mission) {
  if (mission == "door") {
    return {{"fell", "==", 0.0},
            {"qp_failures", "<=", 0.0},
            {"torque_limit_violations", "<=", 0.0},
            {"com_x_rms_m", "<=", 0.01},
            {"wheel_rms_rad", "<=", 0.02},
            // Over the push: the top-level value is over the whole contact, which the release
            // prolongs (docs/results.md, "Release from the door").
            {"phases.push.ee_pos_rms_m", "<=", 0.03},
            {"door_max_angle_rad", ">=", 0.6}};
  }
  if (mission == "wall") {
    return {{"fell", "==", 0.0},
            {"qp_failures", "<=", 0.0},
            {"com_z_rms_m", "<=", 0.015},
            {"base_pitch_max_rad", "<=", 0.09},
            {"wall_contact_fraction", ">=", 0.9},
            // The force-regulated wash (docs/controller.md, "Force-regulated hand contact").
            {"hand_force_rms_err_n", "<=", 2.0},
            {"phases.wash.ee_rot_rms_rad", "<=", 0.05}};
  }
  return {};
}

void ErrorSums::Add(const TickRecord& r) {
  ++n;
  const Eigen::Vector3d e = r.p_WG - r.p_WG_ref;
  com2 += e.squaredNorm();
  com_x2 += e.x() * e.x();
  com_z2 += e.z() * e.z();
  wheel2 += (r.q_wheel - r.q_wheel_ref).squaredNorm() / 4.0;  // mean over the four wheels
  ee_pos2 += (r.p_WE - r.p_WE_ref).squaredNorm();
  ee_rot2 += r.ee_rot_err_rad * r.ee_rot_err_rad;
}

SimReport::SimReport(const std::string& dir, const ReportSetup& setup)
    : dir_(dir),
      setup_(setup),
      phases_(setup.phase_names.size()),
      phase_begin_(setup.phase_names.size(), -1.0),
      phase_end_(setup.phase_names.size(), -1.0) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  const std::string path = dir_ + "/timeseries.csv";
  csv_ = std::fopen(path.c_str(), "w");
  if (csv_ == nullptr) throw wbc::ConfigError(path + ": cannot open for writing");
  std::fputs(
      "t,phase,com_x_des,com_y_des,com_z_des,com_x,com_y,com_z,roll,pitch,yaw,"
      "wheel_lf_des,wheel_rf_des,wheel_lh_des,wheel_rh_des,wheel_lf,wheel_rf,wheel_lh,wheel_rh,"
      "ee_x_des,ee_y_des,ee_z_des,ee_x,ee_y,ee_z,ee_rot_err,"
      "ee_bx_des,ee_by_des,ee_bz_des,ee_bx,ee_by,ee_bz,"
      "ee_broll_des,ee_bpitch_des,ee_byaw_des,ee_broll,ee_bpitch,ee_byaw,"
      "fn_lf,fn_rf,fn_lh,fn_rh,ee_contact,ee_object,ee_fn,door_angle,"
      "controller_status,qp_status,qp_iterations,qp_time_us,hand_force_cmd,hand_push\n",
      csv_);
}

SimReport::~SimReport() {
  if (csv_ != nullptr) std::fclose(csv_);
}

void SimReport::Add(const TickRecord& r) {
  std::fprintf(csv_, "%.4f,%d", r.t_s, r.phase);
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
  std::fprintf(csv_, ",%.6g", r.ee_rot_err_rad);
  put3(r.p_BE_ref);
  put3(r.p_BE);
  put3(r.rpy_BE_ref);
  put3(r.rpy_BE);
  for (double f : r.normal_force_n) std::fprintf(csv_, ",%.6g", f);
  std::fprintf(csv_, ",%d,%d,%.6g,%.6g", r.ee_in_contact ? 1 : 0, r.ee_contact_object,
               r.ee_normal_force_n, r.door_angle_rad);
  std::fprintf(csv_, ",%s,%s,%d,%.3f,%.6g,%.6g\n", wbc::ToString(r.status),
               wbc::qp::ToString(r.qp_status), r.qp_iterations, r.qp_time_s * 1e6,
               r.hand_force_cmd_n, r.hand_push_n);
  // The hand's force row: the regulated push's error, the largest push under any row.
  if (r.hand_force_mode == static_cast<int>(wbc::HandForceMode::kRegulate)) {
    const double e = r.hand_push_n - r.hand_force_cmd_n;
    hand_force_err2_ += e * e;
    ++hand_force_ticks_;
  }
  if (r.hand_force_mode != 0) {
    hand_push_max_ = std::max(hand_push_max_, r.hand_push_n);
    hand_row_ticks_ += 1;
    // The sustained push: the median of the last kPushWindowTicks ticks under a row (an
    // impact's impulse of a tick or two, 200 N in the simulator, is not what a row can bound).
    hand_push_window_[static_cast<std::size_t>(hand_row_ticks_ % kPushWindowTicks)] = r.hand_push_n;
    if (hand_row_ticks_ >= kPushWindowTicks) {
      std::array<double, kPushWindowTicks> sorted = hand_push_window_;
      std::nth_element(sorted.begin(), sorted.begin() + kPushWindowTicks / 2, sorted.end());
      hand_push_sustained_max_ = std::max(hand_push_sustained_max_, sorted[kPushWindowTicks / 2]);
    }
  }

  all_.Add(r);
  if (r.phase >= 0 && r.phase < static_cast<int>(phases_.size())) {
    const std::size_t p = static_cast<std::size_t>(r.phase);
    phases_[p].Add(r);
    if (phase_begin_[p] < 0.0) phase_begin_[p] = r.t_s;
    phase_end_[p] = r.t_s;
  }
  if (setup_.contact_window.Contains(r.t_s)) {
    contact_.Add(r);
    ++window_ticks_;
    if (r.ee_in_contact) ++ee_contact_ticks_;
    if (r.ee_contact_object == static_cast<int>(ContactObject::kWall) &&
        r.ee_normal_force_n >= setup_.wall_force_min_n &&
        r.ee_normal_force_n <= setup_.wall_force_max_n) {
      ++wall_ok_ticks_;
    }
    const double f = r.ee_in_contact ? r.ee_normal_force_n : 0.0;
    wall_force_min_seen_ = window_ticks_ == 1 ? f : std::min(wall_force_min_seen_, f);
    wall_force_max_seen_ = std::max(wall_force_max_seen_, f);
    wall_force_sum_ += f;
  }
  const Eigen::Vector3d e = r.p_WG - r.p_WG_ref;
  com_max_err_ = std::max(com_max_err_, e.norm());
  pitch_max_ = std::max(pitch_max_, std::abs(r.rpy.y()));
  tilt_max_ = std::max(tilt_max_, r.tilt_rad);
  door_max_ = std::max(door_max_, r.door_angle_rad);
  if (r.qp_status != wbc::qp::QpStatus::kOptimal) ++qp_failures_;
  if (r.status != wbc::ControllerStatus::kOk) ++controller_failures_;
  if (r.wheels_in_contact < kNumWheels) ++contact_lost_ticks_;
  if (r.torque_clamped) ++torque_clamped_ticks_;
  if (r.torque_at_limit) ++torque_at_limit_ticks_;
  wheel_slip_ticks_ += r.wheels_slipping;
  qp_iterations_max_ = std::max(qp_iterations_max_, r.qp_iterations);
  if (r.tilt_rad > kFallTiltRad || r.base_z_m < kFallBaseHeightM) fell_ = true;
  tick_us_.push_back(r.tick_s * 1e6);
  controller_us_.push_back(r.controller_s * 1e6);
  tick_sum_s_ += r.tick_s;
  const bool touching =
      setup_.contact_object != 0 && r.ee_in_contact && r.ee_contact_object == setup_.contact_object;
  ee_ticks_.push_back(EeTick{r.t_s, r.phase, (r.p_WE - r.p_WE_ref).squaredNorm(),
                             r.ee_rot_err_rad * r.ee_rot_err_rad, touching});
}

std::string SimReport::Finish(double sim_s, double wall_s, std::int64_t torque_clamps,
                              const std::string& scenario) {
  std::fclose(csv_);
  csv_ = nullptr;
  const bool windowed = !setup_.contact_window.empty();
  // The measured contact: from the first to the last tick touching the plan's object (the
  // door's hand stays on the panel well into the release, docs/results.md). Without one (no
  // touch, or a log without contact data: wbcd-log) the plan's window, else the whole run.
  std::size_t first = ee_ticks_.size(), last = 0;
  for (std::size_t k = 0; k < ee_ticks_.size(); ++k) {
    if (!ee_ticks_[k].touching) continue;
    first = std::min(first, k);
    last = k;
  }
  const bool measured = first < ee_ticks_.size();
  ErrorSums ee = windowed ? contact_ : all_;
  std::vector<ErrorSums> phase_contact(phases_.size());
  if (measured) {
    ee = ErrorSums{};
    for (std::size_t k = first; k <= last; ++k) {
      const EeTick& e = ee_ticks_[k];
      AddEe(e, &ee);
      if (e.phase >= 0 && e.phase < static_cast<int>(phases_.size())) {
        AddEe(e, &phase_contact[static_cast<std::size_t>(e.phase)]);
      }
    }
  }
  nlohmann::json j;
  j["scenario"] = scenario;
  j["mission"] = setup_.mission;
  j["sim_time_s"] = sim_s;
  j["ticks"] = all_.n;
  j["com_rms_m"] = Rms(all_.com2, all_.n);
  j["com_x_rms_m"] = Rms(all_.com_x2, all_.n);
  j["com_z_rms_m"] = Rms(all_.com_z2, all_.n);
  j["com_max_err_m"] = com_max_err_;
  j["wheel_rms_rad"] = Rms(all_.wheel2, all_.n);
  // Over the measured contact, else the plan's contact phase, else the whole run (above).
  // null when the window has no tick (a run that stopped with a fall before it): not a 0 error.
  j["ee_pos_rms_m"] = ee.n > 0 ? nlohmann::json(Rms(ee.ee_pos2, ee.n)) : nlohmann::json(nullptr);
  j["ee_rot_rms_rad"] = ee.n > 0 ? nlohmann::json(Rms(ee.ee_rot2, ee.n)) : nlohmann::json(nullptr);
  // [first touch, last touch] when measured (both ticks included), else the plan's [begin, end).
  j["ee_rms_window_s"] =
      measured ? nlohmann::json::array({ee_ticks_[first].t_s, ee_ticks_[last].t_s})
      : windowed
          ? nlohmann::json::array({setup_.contact_window.begin_s, setup_.contact_window.end_s})
          : nlohmann::json(nullptr);
  j["ee_rms_window_source"] = measured ? "contact" : windowed ? "plan" : "run";
  j["base_pitch_max_rad"] = pitch_max_;
  j["base_tilt_max_rad"] = tilt_max_;
  j["door_max_angle_rad"] = door_max_;
  const double window_n = static_cast<double>(std::max<std::int64_t>(window_ticks_, 1));
  j["ee_contact_fraction"] = windowed ? static_cast<double>(ee_contact_ticks_) / window_n : 0.0;
  if (setup_.mission == "wall") {
    j["wall_contact_fraction"] = static_cast<double>(wall_ok_ticks_) / window_n;
    j["wall_force_band_n"] = {setup_.wall_force_min_n, setup_.wall_force_max_n};
    j["wall_force_min_n"] = wall_force_min_seen_;
    j["wall_force_max_n"] = wall_force_max_seen_;
    j["wall_force_mean_n"] = wall_force_sum_ / window_n;
  } else {
    j["wall_contact_fraction"] = nullptr;  // no wall in this mission
  }
  // Over the ticks with a regulating force row (null without one): measured push minus command.
  j["hand_force_rms_err_n"] = hand_force_ticks_ > 0
                                  ? nlohmann::json(Rms(hand_force_err2_, hand_force_ticks_))
                                  : nlohmann::json(nullptr);
  j["hand_force_ticks"] = hand_force_ticks_;
  // The largest push along the row's axis on any tick with a force row (null without one).
  j["hand_push_max_n"] =
      hand_row_ticks_ > 0 ? nlohmann::json(hand_push_max_) : nlohmann::json(nullptr);
  // ... and of its medians over kPushWindowTicks consecutive ticks under a row.
  j["hand_push_sustained_max_n"] = hand_row_ticks_ >= kPushWindowTicks
                                       ? nlohmann::json(hand_push_sustained_max_)
                                       : nlohmann::json(nullptr);
  j["qp_failures"] = qp_failures_;
  j["controller_failures"] = controller_failures_;
  j["contact_lost_ticks"] = contact_lost_ticks_;
  j["qp_iterations_max"] = qp_iterations_max_;
  // A violation: a tick on which the torque the controller wanted (QP + joint impedance) or the
  // command the backend got was beyond an effort limit and had to be clamped. A QP solution on
  // its torque bound is not one (it is inside the limits); those ticks are counted apart.
  j["torque_limit_violations"] = std::max(torque_clamps, torque_clamped_ticks_);
  j["torque_at_limit_ticks"] = torque_at_limit_ticks_;
  j["wheel_slip_ticks"] = wheel_slip_ticks_;  // wheel-ticks flagged slipping (wheel_slip.h)
  j["tick_us_p50"] = Percentile(tick_us_, 0.50);
  j["tick_us_p99"] = Percentile(tick_us_, 0.99);
  // The controller's Update alone (host clock, measured beside the run: reported, not a target).
  double controller_sum_us = 0.0;
  for (double us : controller_us_) controller_sum_us += us;
  j["controller_us_mean"] =
      controller_us_.empty() ? 0.0 : controller_sum_us / static_cast<double>(controller_us_.size());
  j["controller_us_p99"] = Percentile(controller_us_, 0.99);
  // Physics + controller only (read, Update, write); the run's wall time includes the logging.
  j["realtime_factor"] = tick_sum_s_ > 0.0 ? sim_s / tick_sum_s_ : 0.0;
  j["realtime_factor_with_logging"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  j["fell"] = fell_;
  nlohmann::json phases = nlohmann::json::object();
  for (std::size_t p = 0; p < phases_.size(); ++p) {
    if (phases_[p].n == 0) continue;
    nlohmann::json ph = ErrorsJson(phases_[p]);
    ph["t_begin_s"] = phase_begin_[p];
    ph["t_end_s"] = phase_end_[p];
    // The part of the phase inside the measured contact (0 ticks: none of it).
    const ErrorSums& c = phase_contact[p];
    ph["contact_ticks"] = c.n;
    ph["contact_ee_pos_rms_m"] = Rms(c.ee_pos2, c.n);
    ph["contact_ee_rot_rms_rad"] = Rms(c.ee_rot2, c.n);
    // A phase name can repeat in a plan's list only once; keep the index for the CSV's column.
    phases[setup_.phase_names[p]] = ph;
  }
  j["phases"] = phases;
  if (setup_.judge_targets && !MissionTargets(setup_.mission).empty()) {
    bool met = false;
    j["targets"] = JudgeTargets(j, setup_.mission, &met);
    j["targets_met"] = met;
  }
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
          "set grid\nset key below\n"
          "data = '"
       << dir_ << "/timeseries.csv'\n"
       << "des(c) = column(c.'_des')\n"
       // Fig. 6(1a)/(2a): quadruped CoM, forward x and vertical z, desired and actual.
       << "set terminal pngcairo size 1000,700\n"
       << "set output '" << dir_ << "/fig6a_com.png'\n"
       << "set multiplot layout 2,2 title 'quadruped CoM (Fig. 6a)'\n"
       << "set xlabel 't [s]'\n"
       << "set ylabel 'x [m]'\nplot data using 1:(des('com_x')) with lines title 'desired', "
          "data using 1:(column('com_x')) with lines title 'actual'\n"
       << "set ylabel 'x error [m]'\nplot data using 1:(column('com_x')-des('com_x')) with "
          "lines title 'actual - desired'\n"
       << "set ylabel 'z [m]'\nplot data using 1:(des('com_z')) with lines title 'desired', "
          "data using 1:(column('com_z')) with lines title 'actual'\n"
       << "set ylabel 'z error [m]'\nplot data using 1:(column('com_z')-des('com_z')) with "
          "lines title 'actual - desired'\n"
       << "unset multiplot\n"
       // Fig. 6(1b)/(2b): the FL wheel desired and actual, the four wheels' errors.
       << "set output '" << dir_ << "/fig6b_wheels.png'\n"
       << "set multiplot layout 2,1 title 'wheel rotation (Fig. 6b)'\n"
       << "set ylabel 'FL wheel [rad]'\nplot data using 1:(des('wheel_lf')) with lines title "
          "'desired', data using 1:(column('wheel_lf')) with lines title 'actual'\n"
       << "set ylabel 'error [rad]'\nplot for [w in 'lf rf lh rh'] data using "
          "1:(column('wheel_'.w)-des('wheel_'.w)) with lines title w\n"
       << "unset multiplot\n"
       // Fig. 6(1c)/(2c): the end effector in the base frame, orientation and position.
       << "set terminal pngcairo size 1200,700\n"
       << "set output '" << dir_ << "/fig6c_end_effector.png'\n"
       << "set multiplot layout 2,3 title 'end effector in the base frame (Fig. 6c)'\n"
       << "do for [a in 'roll pitch yaw'] { set ylabel a.' [rad]'; plot data using "
          "1:(des('ee_b'.a)) with lines title 'desired', data using 1:(column('ee_b'.a)) with "
          "lines title 'actual' }\n"
       << "do for [a in 'x y z'] { set ylabel a.' [m]'; plot data using 1:(des('ee_b'.a)) with "
          "lines title 'desired', data using 1:(column('ee_b'.a)) with lines title 'actual' }\n"
       << "unset multiplot\n"
       // The environment: door angle and the end effector's contact force.
       << "set terminal pngcairo size 1000,500\n"
       << "set output '" << dir_ << "/contact.png'\n"
       << "set multiplot layout 1,2 title 'environment'\n"
       << "set ylabel 'door angle [rad]'\nplot data using 1:(column('door_angle')) with lines "
          "title 'door'\n"
       << "set ylabel 'end-effector normal force [N]'\nplot data using 1:(column('ee_fn')) with "
          "lines title 'ee'\n"
       << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "wbcd-sim: warning: gnuplot failed on %s\n", script.c_str());
  }
}

}  // namespace wbcd::sim
