// tp-keys: the DDS Security keystore of a trackpilot deployment (security/keystore.hpp).
//
//   tp-keys init KEYSTORE --deployment deploy/security/deployment.yaml
//   tp-keys add KEYSTORE HOST/NAME [--role ROLE] [--valid-from DATE] [--valid-until DATE]
//   tp-keys renew KEYSTORE [HOST/NAME ...] [--days N]
//   tp-keys revoke KEYSTORE HOST/NAME
//   tp-keys expiring KEYSTORE [--days 30]      exit 1 when something expires within the days
//   tp-keys list KEYSTORE                      identities, roles, validity, rights
//
// Exit codes: 0 ok, 1 a failure (or, for expiring, something expires soon), 2 a usage error.
#include <CLI/CLI.hpp>

#include <ctime>
#include <iomanip>
#include <iostream>

#include "bus/topic_table.hpp"
#include "cli/cli.hpp"
#include "security/keystore.hpp"
#include "security/pki.hpp"

namespace {

namespace sec = tp::security;

std::string date_of(std::time_t t) {
  return t == 0 ? "-" : sec::iso_utc(t) + "Z";
}

sec::Identity parse_id(const std::string& text, const std::string& role) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw std::invalid_argument("identity '" + text + "': want HOST/NAME, e.g. vehicle/control");
  sec::Identity id{text.substr(0, slash), text.substr(slash + 1), role};
  if (id.role.empty()) id.role = id.name;
  sec::check_identity(id);
  return id;
}

void print_list(const sec::Keystore& ks) {
  const auto d = ks.deployment();
  std::cout << "keystore " << ks.root() << ": deployment " << d.name << ", production domains "
            << d.production.text() << ", simulation domains " << d.simulation.text() << "\n";
  for (const auto& id : d.identities) {
    const auto f = sec::enclave_files(ks.root(), id.id());
    std::cout << "  " << std::left << std::setw(26) << id.id() << " role " << std::setw(9)
              << id.role;
    try {
      const auto st = sec::check_enclave(f);
      std::cout << " " << st.subject << ", valid " << date_of(st.not_before) << " to "
                << date_of(st.not_after);
    } catch (const std::exception& e) {
      std::cout << " BROKEN: " << e.what();
    }
    std::cout << "\n      writes:";
    for (const auto& t : tp::bus::topics_written_by(id.role)) std::cout << " " << t;
    std::cout << "\n      reads: ";
    for (const auto& t : tp::bus::topics_read_by(id.role)) std::cout << " " << t;
    std::cout << (tp::bus::simulation_only_role(id.role) ? "\n      (simulation domains only)" : "")
              << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tp-keys: DDS Security keystore of a trackpilot deployment (CAs, identities, "
      "governance, permissions)"};
  app.require_subcommand(1);
  std::string keystore, deployment, identity, role, valid_from, valid_until;
  std::vector<std::string> ids;
  int days = 0;

  auto* init =
      app.add_subcommand("init", "create the CAs, governance and every identity of a deployment");
  init->add_option("keystore", keystore, "keystore folder (created)")->required();
  init->add_option("--deployment", deployment, "deployment description (YAML)")
      ->required()
      ->check(CLI::ExistingFile);

  auto* add = app.add_subcommand("add", "add one identity");
  add->add_option("keystore", keystore, "keystore folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  add->add_option("identity", identity, "HOST/NAME, e.g. vehicle/control_standby")->required();
  add->add_option("--role", role, "its role (default: NAME)");
  add->add_option("--valid-from", valid_from, "start of validity, YYYY-MM-DD[THH:MM:SS] UTC");
  add->add_option("--valid-until", valid_until, "end of validity, YYYY-MM-DD[THH:MM:SS] UTC");

  auto* renew = app.add_subcommand("renew", "new keys, certificates and permissions");
  renew->add_option("keystore", keystore, "keystore folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  renew->add_option("identity", ids, "HOST/NAME (default: every identity)");
  renew->add_option("--days", days, "validity in days (default: the deployment's)")
      ->check(CLI::Range(1, 3650));

  auto* revoke = app.add_subcommand(
      "revoke", "remove an identity: new permissions CA, every other permissions re-signed");
  revoke->add_option("keystore", keystore, "keystore folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  revoke->add_option("identity", identity, "HOST/NAME")->required();

  auto* expiring = app.add_subcommand(
      "expiring", "list what expires within --days (exit status 1 when anything does)");
  expiring->add_option("keystore", keystore, "keystore folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  days = 30;
  expiring->add_option("--days", days, "window in days (default 30)")->check(CLI::Range(0, 36500));

  auto* list =
      app.add_subcommand("list", "identities, roles, validity and what each may write and read");
  list->add_option("keystore", keystore, "keystore folder")
      ->required()
      ->check(CLI::ExistingDirectory);

  TP_CLI_PARSE(app, argc, argv);
  const std::time_t now = std::time(nullptr);
  sec::Keystore ks(keystore);
  try {
    if (*init) {
      const auto d = sec::load_deployment(deployment);
      ks.init(d, now);
      std::cout << "tp-keys: keystore " << keystore << " holds "
                << ks.deployment().identities.size()
                << " identities; copy enclaves/HOST/ to each host (deploy/systemd/install.sh "
                   "--keystore), keep private/ here\n";
    } else if (*add) {
      const auto id = parse_id(identity, role);
      const std::time_t from = valid_from.empty() ? 0 : sec::parse_utc(valid_from);
      const std::time_t until = valid_until.empty() ? 0 : sec::parse_utc(valid_until);
      ks.add(id, now, from, until);
      std::cout << "tp-keys: added " << id.id() << " (role " << id.role << ")\n";
    } else if (*renew) {
      ks.renew(ids, now, days);
      std::cout << "tp-keys: renewed "
                << (ids.empty() ? std::string("every identity")
                                : std::to_string(ids.size()) + " identities")
                << "\n";
    } else if (*revoke) {
      const auto hosts = ks.revoke(identity, now);
      std::cout << "tp-keys: revoked " << identity
                << "; the permissions CA is new: re-install the enclaves of";
      for (const auto& h : hosts) std::cout << " " << h;
      std::cout << "\n";
    } else if (*expiring) {
      int soon = 0;
      for (const auto& e : ks.expiries()) {
        if (e.not_after > now + static_cast<std::time_t>(days) * 86400) continue;
        ++soon;
        const double left = (static_cast<double>(e.not_after) - static_cast<double>(now)) / 86400.0;
        std::cout << std::left << std::setw(48) << e.what << " " << date_of(e.not_after) << "  "
                  << (left < 0 ? "EXPIRED" : std::to_string(static_cast<int>(left)) + " days left")
                  << "\n";
      }
      std::cout << "tp-keys: " << soon << " expire within " << days << " days\n";
      return soon ? tp::cli::kExitFailure : tp::cli::kExitOk;
    } else if (*list) {
      print_list(ks);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "tp-keys: " << e.what() << "\n";
    return tp::cli::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "tp-keys: " << e.what() << "\n";
    return tp::cli::kExitFailure;
  }
  return tp::cli::kExitOk;
}
