// bench_crypto: what DDS Security's builtin.AES-GCM-GMAC costs per sample on this machine, the
// figure behind the governance's choice of sign or encrypt per topic class
// (security/documents.cpp, protection_of). The plugin signs with AES-GMAC (a GCM tag over the
// bytes, nothing hidden) and encrypts with AES-GCM (the bytes encrypted and tagged); both run
// through OpenSSL's EVP interface, as here. Sizes: a sensor sample, a state sample, a mission of
// 100 way points and a camera frame (1 MiB, the CameraFrame bound).
//
//   bench_crypto [--seconds S] [--out FILE.md]
#include <openssl/evp.h>
#include <openssl/opensslv.h>
#include <openssl/rand.h>

#include <CLI/CLI.hpp>

#include <array>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "bench_common.hpp"
#include "cli/cli.hpp"

namespace {

using tp::bench::mono_ns;

/// One AES-GCM operation over `data`: GMAC (the bytes as additional authenticated data only) or
/// encryption (the bytes as plaintext). Returns false on an OpenSSL error.
bool gcm_once(EVP_CIPHER_CTX* ctx, const EVP_CIPHER* cipher, const unsigned char* key,
              const unsigned char* iv, const std::vector<unsigned char>& data,
              std::vector<unsigned char>& out, bool encrypt) {
  int len = 0;
  unsigned char tag[16];
  if (EVP_EncryptInit_ex(ctx, cipher, nullptr, key, iv) != 1) return false;
  if (encrypt) {
    if (EVP_EncryptUpdate(ctx, out.data(), &len, data.data(), static_cast<int>(data.size())) != 1)
      return false;
  } else {
    if (EVP_EncryptUpdate(ctx, nullptr, &len, data.data(), static_cast<int>(data.size())) != 1)
      return false;
  }
  if (EVP_EncryptFinal_ex(ctx, out.data() + (encrypt ? len : 0), &len) != 1) return false;
  return EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_GCM_GET_TAG, 16, tag) == 1;
}

struct Figure {
  double us_per_op;
  double mib_per_s;
};

Figure measure(const EVP_CIPHER* cipher, std::size_t size, bool encrypt, double seconds) {
  std::array<unsigned char, 32> key{};
  std::array<unsigned char, 12> iv{};
  if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1)
    throw std::runtime_error("RAND_bytes failed");
  std::vector<unsigned char> data(size), out(size + 16);
  for (std::size_t i = 0; i < size; ++i) data[i] = static_cast<unsigned char>(i * 131u);
  EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
  if (!ctx) throw std::runtime_error("EVP_CIPHER_CTX_new failed");
  long n = 0;
  const std::int64_t t0 = mono_ns();
  std::int64_t t = t0;
  const std::int64_t limit = static_cast<std::int64_t>(seconds * 1e9);
  while (t - t0 < limit) {
    for (int k = 0; k < 16; ++k) {
      ++iv[0];  // a new nonce per operation, as the plugin uses
      if (!gcm_once(ctx, cipher, key.data(), iv.data(), data, out, encrypt)) {
        EVP_CIPHER_CTX_free(ctx);
        throw std::runtime_error("AES-GCM failed");
      }
      ++n;
    }
    t = mono_ns();
  }
  EVP_CIPHER_CTX_free(ctx);
  const double s = (t - t0) * 1e-9;
  return {s / n * 1e6, static_cast<double>(size) * n / s / (1024.0 * 1024.0)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cost of DDS Security's AES-GCM-GMAC per sample: sign (GMAC) vs encrypt (GCM)"};
  double seconds = 0.5;
  std::string out;
  app.add_option("--seconds", seconds, "time per figure [s]")->check(CLI::Range(0.01, 60.0));
  app.add_option("--out", out, "write a Markdown fragment with the table and settings");
  TP_CLI_PARSE(app, argc, argv);

  struct Size {
    const char* what;
    std::size_t bytes;
  };
  const std::array<Size, 5> sizes{{{"sensor sample (YawRate)", 72},
                                   {"state sample (NavState)", 256},
                                   {"mission, 100 way points", 2500},
                                   {"64 KiB", 64 * 1024},
                                   {"camera frame (1 MiB)", 1024 * 1024}}};
  tp::bench::Table t;
  t.head = {"sample",         "bytes",         "GMAC-128 us", "GCM-128 us", "GCM/GMAC",
            "GMAC-128 MiB/s", "GCM-128 MiB/s", "GMAC-256 us", "GCM-256 us"};
  bool finite = true;
  try {
    for (const auto& sz : sizes) {
      const Figure s128 = measure(EVP_aes_128_gcm(), sz.bytes, false, seconds);
      const Figure e128 = measure(EVP_aes_128_gcm(), sz.bytes, true, seconds);
      const Figure s256 = measure(EVP_aes_256_gcm(), sz.bytes, false, seconds);
      const Figure e256 = measure(EVP_aes_256_gcm(), sz.bytes, true, seconds);
      finite = finite && std::isfinite(s128.us_per_op) && std::isfinite(e128.us_per_op);
      t.rows.push_back(
          {sz.what, std::to_string(sz.bytes), tp::bench::fmt("%.2f", s128.us_per_op),
           tp::bench::fmt("%.2f", e128.us_per_op),
           tp::bench::fmt("%.2f", e128.us_per_op / s128.us_per_op),
           tp::bench::fmt("%.0f", s128.mib_per_s), tp::bench::fmt("%.0f", e128.mib_per_s),
           tp::bench::fmt("%.2f", s256.us_per_op), tp::bench::fmt("%.2f", e256.us_per_op)});
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_crypto: " << e.what() << "\n";
    return 1;
  }
  std::ostringstream settings;
  settings
      << "- machine: " << tp::bench::machine() << "; " << OPENSSL_VERSION_TEXT
      << "; one thread; load averages 1/5/15 min: " << tp::bench::loadavg() << "\n"
      << "- per figure " << seconds
      << " s of back-to-back operations, a new 96-bit nonce each; GMAC = AES-GCM with the "
         "bytes as additional data only (what the plugin's SIGN computes), GCM = the bytes "
         "encrypted and tagged (ENCRYPT); the plugin's default key is AES-128\n"
      << "- not included: the plugin's CDR framing, key lookup and copies, the same for both\n";
  std::cout << "AES-GCM-GMAC per sample [us]\n" << t.text() << "\n" << settings.str();
  return tp::bench::finish("bench_crypto", out,
                           "### DDS Security crypto cost: sign (GMAC) vs encrypt (GCM)\n\n" +
                               t.markdown() + "\n" + settings.str(),
                           finite, "");
}
