// The JSON documents of the app (summary.json, study.json, optimise.json,
// pareto.json and the same on stdout with --json) are built as
// nlohmann::ordered_json values, so each object keeps its keys in the order they
// are inserted, and written by json_document. Internal to pistonopt_app: the
// public headers speak std::string.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "app/output.h"

namespace pistonopt {

struct Evaluation;
struct OptimiseConfig;
class ModelConfig;

using OrderedJson = nlohmann::ordered_json;

// A number as a JSON value: null when not finite; an integer when it is a whole
// number of magnitude below 2^53 (written without a fraction, "1620", as the
// shortest round-trip form has it); the double otherwise, which nlohmann writes
// in a form that reads back exactly.
OrderedJson json_number_value(double value);

// A summary field's value as a JSON value (numbers through json_number_value).
OrderedJson json_field_value(const SummaryField::Value& value);

// The text of a document: two-space indentation, UTF-8 as is (bytes that are not
// valid UTF-8 become U+FFFD instead of an exception), and a final newline.
std::string json_document(const OrderedJson& document);

// The "version" of every document: the program's version and commit
// (version_label, app/version.h).
OrderedJson version_json();

// The "inputs" of a document: every config key (its dotted name) with its value
// in the run of config, null for a key without one (resolved_keys,
// optim/model_config.h). Throws ConfigError when the config does not build.
// Defined in provenance.cc.
OrderedJson inputs_json(const ModelConfig& config);

// The inputs of the runs of an optimisation file (optimise.json, pareto.json,
// sample.json): "inputs" of the base config with the file's and the command
// line's set and, when there are operating points, "operating_point_inputs":
// {point: its inputs}. The design variables' values are each evaluation's.
void add_run_inputs(OrderedJson& document, const OptimiseConfig& config);

// One evaluation of an optimisation as a JSON object: every summary key (null
// where it has none), "design" {key: value}, "feasible", "objective", "index"
// (optimise.json, pareto.json). Defined in optimise_report.cc.
OrderedJson evaluation_json(const OptimiseConfig& config, const Evaluation& e);

}  // namespace pistonopt
