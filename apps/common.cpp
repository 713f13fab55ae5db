#include "common.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <cmath>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <tbb/global_control.h>

namespace ecgtwin::cli {

namespace {

/// "ENUM:value in {dominant->1,r->0} OR {1,0}" -> "dominant, r"; "" if not a choice list.
std::string choices_of(const std::string& type_name) {
  const auto open = type_name.find('{');
  const auto close = type_name.find('}', open);
  if (open == std::string::npos || close == std::string::npos) return "";
  std::string list, item;
  std::istringstream in(type_name.substr(open + 1, close - open - 1));
  while (std::getline(in, item, ',')) {
    item = item.substr(0, item.find("->"));
    list += (list.empty() ? "" : ", ") + item;
  }
  return list;
}

/// INT/FLOAT/TEXT/... with any validator text stripped, in plain words.
std::string value_word(const std::string& type_name) {
  const std::string base = type_name.substr(0, type_name.find_first_of(":=[ "));
  if (base == "INT" || base == "UINT") return "INTEGER";
  if (base == "FLOAT") return "NUMBER";
  if (base == "FILE" || base == "DIR" || base == "PATH") return base;
  if (base == "ENUM") return "NAME";
  return base.empty() ? "VALUE" : "TEXT";
}

class PlainFormatter : public CLI::Formatter {
public:
  std::string make_option_name(const CLI::Option* opt, bool positional) const override {
    // Negated flags are declared "!--no-x" and CLI11 prints them as "--no-x{false}".
    return std::regex_replace(CLI::Formatter::make_option_name(opt, positional), std::regex("\\{[^}]*\\}"), "");
  }
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::string out;
    if (opt->get_type_size() != 0) {
      const std::string type = opt->get_type_name();
      out += " " + value_word(type);
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
      else if (opt->get_expected_min() > 1) out += " (" + std::to_string(opt->get_expected()) + " values)";
      if (opt->get_required()) out += " (required)";
    }
    return out;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string desc = opt->get_description();
    const std::string choices = choices_of(opt->get_type_name());
    if (!choices.empty() && desc.find(choices) == std::string::npos) desc += "; one of: " + choices;
    const std::string def = opt->get_default_str();
    if (opt->get_type_size() != 0 && !def.empty() && def.size() < 40 && desc.find("default") == std::string::npos)
      desc += " (default " + def + ")";
    return desc;
  }
};

} // namespace

std::shared_ptr<CLI::Formatter> plain_formatter() { return std::make_shared<PlainFormatter>(); }

CLI::Validator output_file() {
  return CLI::Validator(
      [](std::string& path) {
        try {
          check_output_path(path);
        } catch (const IoError& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "", "output file");
}

void add_unused_shared_flags(CLI::App* sub, Common& c, bool threads, bool seed, bool json) {
  if (threads)
    sub->add_option("--threads", c.threads, "Accepted for uniformity; this verb runs on one thread")
        ->check(CLI::NonNegativeNumber.description(""));
  if (seed) sub->add_option("--seed", c.seed, "Accepted for uniformity; this verb makes no random choice");
  if (json) sub->add_flag("--json", c.json, "Print a JSON summary on stdout");
}

void add_quiet(CLI::App* sub, Common& c) { sub->add_flag("-q,--quiet", c.quiet, "No logs on stderr"); }

void add_threads(CLI::App* sub, Common& c) {
  sub->add_option("--threads", c.threads, "Worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.find_first_not_of("0123456789") == std::string::npos && !v.empty() && v.size() < 6
                       ? std::string()
                       : "--threads " + v + ": give 0 (all cores) or a positive number of threads";
          },
          "", "thread count"));
}

void add_seed(CLI::App* sub, Common& c) {
  sub->add_option("--seed", c.seed, "Seed of every random choice (recorded in the outputs)");
}

void add_json(CLI::App* sub, Common& c) { sub->add_flag("--json", c.json, "Print JSON on stdout"); }

void add_tags(CLI::App* sub, Common& c) {
  // No CLI::ExistingFile check: a missing file is an I/O error (exit 3), reported by
  // the reader, not a usage error (exit 2).
  sub->add_option("--tags", c.tags, "Tag table JSON (tissue name -> tag numbers); default numbering if absent");
}

CLI::Option* add_output(CLI::App* sub, Common& c, const std::string& what, bool required, bool folder) {
  auto* o = sub->add_option("-o,--output", c.output, what);
  if (!folder) o->check(output_file());
  if (required) o->required();
  return o;
}

CLI::Option* add_input(CLI::App* sub, std::string& path, const std::string& name,
                       const std::string& what) {
  return sub->add_option(name, path, what)->required(); // a missing file: exit 3 from the reader
}

void add_clearance_flags(CLI::App* sub, ClearanceFlags& f) {
  auto* halo = sub->add_option("--halo", f.halo, "halo.json (centre, radius) to keep clear of")->check(CLI::ExistingFile);
  auto* hc = sub->add_option("--halo-centre", f.halo_centre, "Halo centre x,y,z (mm)")->excludes(halo);
  sub->add_option("--halo-radius", f.halo_radius, "Halo radius (mm)")->needs(hc);
  hc->needs("--halo-radius");
  sub->add_option("--against", f.against, "Model whose skin and organ surfaces to keep clear of (when there is no halo)")
      ->check(CLI::ExistingFile)->excludes(halo)->excludes(hc);
  sub->add_option("--clearance", f.clearance, "Minimum clearance, mm (default: 2 x the heart surface's mean edge length)")
      ->check(CLI::Validator(
          [](std::string& v) {
            const std::optional<double> x = parse_double(v);
            return x && std::isfinite(*x) && *x >= 0 ? std::string()
                                                     : "--clearance " + v + ": give a finite number of mm, 0 or more";
          },
          "", "clearance"));
}

std::vector<std::string> tissue_names(const TagTable& tags) {
  std::vector<std::string> names;
  for (const auto& [name, list] : tags.tags) names.push_back(name);
  return names;
}

std::unique_ptr<tbb::global_control> apply_threads(const Common& c) {
  if (c.threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(c.threads));
}

void log(const Common& c, const std::string& verb, const std::string& message) {
  if (!c.quiet) std::cerr << "ecgtwin " << verb << ": " << message << '\n';
}

} // namespace ecgtwin::cli
