#include "duet/experiments/provenance.h"

#include <openssl/evp.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "duet/input_error.h"

namespace duet::experiments {

namespace {

RunProvenance& stored() {
  static RunProvenance p;
  return p;
}

}  // namespace

void setRunProvenance(RunProvenance p) { stored() = std::move(p); }

const RunProvenance& runProvenance() { return stored(); }

std::string calcFileSha256(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("OpenSSL: SHA-256 is not available");
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
    if (EVP_DigestUpdate(ctx.get(), buf, std::size_t(in.gcount())) != 1)
      throw std::runtime_error("OpenSSL: SHA-256 update failed");
  if (in.bad()) throw InputError(file.string() + ": cannot read file");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_DigestFinal_ex(ctx.get(), md, &n) != 1) throw std::runtime_error("OpenSSL: SHA-256 final failed");
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) {
    char two[3];
    std::snprintf(two, sizeof two, "%02x", md[i]);
    hex += two;
  }
  return hex;
}

nlohmann::json provenanceJson(const robot::RobotModel* model) {
  const RunProvenance& run = runProvenance();
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  nlohmann::json j;
  j["duet_version"] = run.duet_version.empty() ? std::string(DUET_PROJECT_VERSION) : run.duet_version;
  j["duet_commit"] = run.duet_commit.empty() ? nlohmann::json(nullptr) : nlohmann::json(run.duet_commit);
  j["simbody_version"] = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
  j["command_line"] = run.command_line;
  if (model) {
    const std::string& file = model->urdf().sourceName();
    j["model"] = {{"file", file},
                  {"sha256", calcFileSha256(file)},
                  {"mass_model", model->massModel() == robot::MassModel::Paper ? "paper" : "urdf"}};
  } else {
    j["model"] = nullptr;
  }
  return j;
}

}  // namespace duet::experiments
