#include "app/cluster/wire.h"

#include <cstring>

namespace pistonopt::cluster {

static_assert(std::is_trivially_copyable_v<StepRecord>);
// A new field of the summary must be sent too (put_summary, get_summary and the
// round-trip test): its size with libstdc++'s string on an LP64 system is that
// of the status, the message, 15 doubles, 7 ints and 3 longs, padding included.
static_assert(sizeof(std::string) != 32 || sizeof(long) != 8 || sizeof(SimulationSummary) == 240,
              "SimulationSummary changed: update put_summary and get_summary");

void WireWriter::put_text(std::string_view text) {
  put(static_cast<std::uint64_t>(text.size()));
  bytes_.append(text.data(), text.size());
}

std::string WireReader::get_text() {
  const std::uint64_t n = count(1);
  std::string text(bytes_.substr(at_, static_cast<std::size_t>(n)));
  at_ += static_cast<std::size_t>(n);
  return text;
}

void WireReader::finish() const {
  if (at_ != bytes_.size()) {
    throw WireError("message has " + std::to_string(bytes_.size() - at_) + " bytes left over");
  }
}

std::uint64_t WireReader::count(std::size_t element_size) {
  const auto n = get<std::uint64_t>();
  if (n > (bytes_.size() - at_) / element_size) {
    throw WireError("message cut short: a length of " + std::to_string(n) + " with " +
                    std::to_string(bytes_.size() - at_) + " bytes left");
  }
  return n;
}

void WireReader::copy_out(void* out, std::size_t size) {
  if (size > bytes_.size() - at_) {
    throw WireError("message cut short: " + std::to_string(size) + " bytes wanted, " +
                    std::to_string(bytes_.size() - at_) + " left");
  }
  if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
  at_ += size;
}

std::string encode_design(const DesignRequest& design) {
  WireWriter w;
  w.put_vector(design.x);
  w.put_vector(design.start);
  return w.take();
}

DesignRequest decode_design(std::string_view bytes) {
  WireReader r(bytes);
  DesignRequest design;
  design.x = r.get_vector<double>();
  design.start = r.get_vector<double>();
  r.finish();
  return design;
}

std::string encode_result(const EvaluatorResult& result) {
  WireWriter w;
  w.put(static_cast<std::uint8_t>(result.ok));
  w.put(static_cast<std::int32_t>(result.status));
  w.put_text(result.reason);
  w.put(static_cast<std::uint64_t>(result.figures.size()));
  for (const auto& [name, value] : result.figures) {
    w.put_text(name);
    w.put(value);
  }
  w.put_vector(result.orbit);
  return w.take();
}

EvaluatorResult decode_result(std::string_view bytes) {
  WireReader r(bytes);
  EvaluatorResult result;
  result.ok = r.get<std::uint8_t>() != 0;
  const auto status = r.get<std::int32_t>();
  if (status < 0 || status > static_cast<std::int32_t>(DesignStatus::failed)) {
    throw WireError("unknown design status " + std::to_string(status));
  }
  result.status = static_cast<DesignStatus>(status);
  result.reason = r.get_text();
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string name = r.get_text();
    result.figures[name] = r.get<double>();
  }
  result.orbit = r.get_vector<double>();
  r.finish();
  return result;
}

namespace {

void put_summary(WireWriter& w, const SimulationSummary& s) {
  w.put(static_cast<std::int32_t>(s.status));
  w.put_text(s.message);
  for (const double v :
       {s.power_hydrodynamic_W, s.power_boundary_W, s.power_total_W, s.wear_rate_m3_per_s,
        s.min_film_m, s.min_film_crank_deg, s.min_film_xi_m, s.min_film_theta_deg,
        s.contact_fraction, s.head_land_flow_m3_per_s, s.indicated_power_W, s.periodic_residual,
        s.wall_time_s, s.min_film_mesh_error, s.power_total_mesh_error, s.mass_balance_error,
        s.content_periodic_residual}) {
    w.put(v);
  }
  for (const long v : {static_cast<long>(s.cycles), static_cast<long>(s.coarse_cycles),
                       static_cast<long>(s.coarse_steps_per_cycle), s.steps_integrated,
                       static_cast<long>(s.shooting_iterations),
                       static_cast<long>(s.steps_per_cycle), static_cast<long>(s.newton_iterations),
                       s.film_evaluations, s.film_jacobians, static_cast<long>(s.cut_steps)}) {
    w.put(v);
  }
}

SimulationSummary get_summary(WireReader& r) {
  SimulationSummary s;
  const auto status = r.get<std::int32_t>();
  if (status < 0 || status > static_cast<std::int32_t>(SimulationStatus::numerical_failure)) {
    throw WireError("unknown simulation status " + std::to_string(status));
  }
  s.status = static_cast<SimulationStatus>(status);
  s.message = r.get_text();
  for (double* v :
       {&s.power_hydrodynamic_W, &s.power_boundary_W, &s.power_total_W, &s.wear_rate_m3_per_s,
        &s.min_film_m, &s.min_film_crank_deg, &s.min_film_xi_m, &s.min_film_theta_deg,
        &s.contact_fraction, &s.head_land_flow_m3_per_s, &s.indicated_power_W, &s.periodic_residual,
        &s.wall_time_s, &s.min_film_mesh_error, &s.power_total_mesh_error, &s.mass_balance_error,
        &s.content_periodic_residual}) {
    *v = r.get<double>();
  }
  s.cycles = static_cast<int>(r.get<long>());
  s.coarse_cycles = static_cast<int>(r.get<long>());
  s.coarse_steps_per_cycle = static_cast<int>(r.get<long>());
  s.steps_integrated = r.get<long>();
  s.shooting_iterations = static_cast<int>(r.get<long>());
  s.steps_per_cycle = static_cast<int>(r.get<long>());
  s.newton_iterations = static_cast<int>(r.get<long>());
  s.film_evaluations = r.get<long>();
  s.film_jacobians = r.get<long>();
  s.cut_steps = static_cast<int>(r.get<long>());
  return s;
}

void put_field(WireWriter& w, const std::vector<std::vector<double>>& rows) {
  w.put(static_cast<std::uint64_t>(rows.size()));
  for (const auto& row : rows) w.put_vector(row);
}

std::vector<std::vector<double>> get_field(WireReader& r) {
  const auto n = r.get<std::uint64_t>();
  std::vector<std::vector<double>> rows;
  for (std::uint64_t i = 0; i < n; ++i) rows.push_back(r.get_vector<double>());
  return rows;
}

}  // namespace

std::string encode_simulation(const SimulationResult& result) {
  WireWriter w;
  put_summary(w, result.summary);
  w.put_vector(result.steps);
  w.put(static_cast<std::uint64_t>(result.snapshots.size()));
  for (const PressureSnapshot& s : result.snapshots) {
    w.put(s.crank_deg);
    w.put_vector(s.xi_m);
    w.put_vector(s.theta_deg);
    put_field(w, s.pressure_Pa);
    put_field(w, s.film_m);
    put_field(w, s.contact_pressure_Pa);
  }
  w.put_vector(result.periodic_state);
  w.put_vector(result.coarse_periodic_state);
  w.put_vector(result.coarse_defect);
  return w.take();
}

SimulationResult decode_simulation(std::string_view bytes) {
  WireReader r(bytes);
  SimulationResult result;
  result.summary = get_summary(r);
  result.steps = r.get_vector<StepRecord>();
  const auto snapshots = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < snapshots; ++i) {
    PressureSnapshot s;
    s.crank_deg = r.get<double>();
    s.xi_m = r.get_vector<double>();
    s.theta_deg = r.get_vector<double>();
    s.pressure_Pa = get_field(r);
    s.film_m = get_field(r);
    s.contact_pressure_Pa = get_field(r);
    result.snapshots.push_back(std::move(s));
  }
  result.periodic_state = r.get_vector<double>();
  result.coarse_periodic_state = r.get_vector<double>();
  result.coarse_defect = r.get_vector<double>();
  r.finish();
  return result;
}

}  // namespace pistonopt::cluster
