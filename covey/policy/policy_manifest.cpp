#include "covey/policy/policy_manifest.h"

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/nn/model_options.h"
#include "covey/policy/networked_options.h"

namespace covey::policy {

PolicyManifest parse_policy_manifest(const nlohmann::json& manifest, const std::string& where) {
  if (!manifest.is_object()) throw InputError(where + ": must be a JSON object");
  PolicyManifest m;
  m.env = json_string(json_field(manifest, "env", where), where + ".env");
  m.env_steps = json_integer(json_field(manifest, "env_steps", where), where + ".env_steps");
  if (m.env_steps < 0) throw InputError(where + ".env_steps = " + std::to_string(m.env_steps) + " is negative");
  const auto& params = json_field(manifest, "env_params", where);
  if (!params.is_object()) throw InputError(where + ".env_params must be an object");
  for (const auto& [k, v] : params.items()) m.env_params[k] = json_string(v, where + ".env_params." + k);
  for (const auto& g : json_array(json_field(manifest, "groups", where), where + ".groups")) {
    PolicyManifest::Group group;
    group.name = json_string(json_field(g, "name", where + ".groups[]"), where + ".groups[].name");
    const std::string gw = where + ".groups." + group.name;
    for (const auto& other : m.groups) {
      if (other.name == group.name) throw InputError(gw + ": the group is listed twice");
    }
    group.policy = json_string(json_field(g, "policy", gw), gw + ".policy");
    if (group.policy == "learn") {
      group.model = json_field(g, "model", gw);
      if (is_networked_model(group.model)) {
        networked_options_from_json(group.model, gw + ".model");
      } else {
        nn::options_from_json(group.model, gw + ".model");
      }
    }
    m.groups.push_back(std::move(group));
  }
  if (manifest.contains("blas_kernels")) {
    m.blas_kernels = json_string(manifest["blas_kernels"], where + ".blas_kernels");
    if (m.blas_kernels != "openblas" && m.blas_kernels != "avx512") {
      throw InputError(where + ".blas_kernels = '" + m.blas_kernels + "' must be \"openblas\" or \"avx512\"");
    }
  }
  return m;
}

}  // namespace covey::policy
