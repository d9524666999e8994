// The web server's rules without a server: text from the bus made safe for JSON, the field
// checks, the credentials file, and the cross-site request checks (services/station/web/guard.hpp).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "station/web/guard.hpp"

namespace tp::station::web {
namespace {

const std::string kFffd = "\xEF\xBF\xBD";

TEST(SanitizeText, KeepsValidUtf8) {
  const std::string s = "h\xC3\xA9llo \xE2\x9C\x93 \xF0\x9D\x84\x9E mission_1";  // é ✓ 𝄞
  EXPECT_EQ(sanitize_text(s), s);
}

TEST(SanitizeText, ReplacesEveryInvalidSequence) {
  EXPECT_EQ(sanitize_text("a\xFFz"), "a" + kFffd + "z");
  EXPECT_EQ(sanitize_text("\xC0\xAF"), kFffd + kFffd);              // overlong '/'
  EXPECT_EQ(sanitize_text("\xED\xA0\x80"), kFffd + kFffd + kFffd);  // UTF-16 surrogate
  EXPECT_EQ(sanitize_text("x\xE2\x82"), "x" + kFffd);               // truncated at the end
  EXPECT_EQ(sanitize_text("\xE2\x82y"), kFffd + "y");               // truncated mid-string
  EXPECT_EQ(sanitize_text("\xF4\x90\x80\x80"), kFffd + kFffd + kFffd + kFffd);  // > U+10FFFF
  EXPECT_EQ(sanitize_text("\x80\xBF"), kFffd + kFffd);  // stray continuations
}

TEST(SanitizeText, StripsControlCharacters) {
  EXPECT_EQ(sanitize_text(std::string("a\x01"
                                      "b\x7F\tc\nd\x1B[31m",
                                      13)),
            "ab c d[31m");
  EXPECT_EQ(sanitize_text(std::string("n\0ul", 4)), "nul");
  EXPECT_EQ(sanitize_text("c1\xC2\x85."), "c1.");                  // NEL (C1)
  EXPECT_EQ(sanitize_text("ok\xE2\x80\xAEtxt.exe"), "oktxt.exe");  // right-to-left override
}

TEST(SanitizeText, CutsAtACharacterBoundary) {
  EXPECT_EQ(sanitize_text("\xC3\xA9\xC3\xA9\xC3\xA9", 5), "\xC3\xA9\xC3\xA9");
  EXPECT_EQ(sanitize_text(std::string(300, 'x'), 256).size(), 256u);
}

// Whatever bytes come in, the result dumps as JSON with nlohmann's strict handler (the one that
// threw and made /api/state answer 500 for good).
TEST(SanitizeText, AnyBytesGiveDumpableJson) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
  for (int i = 0; i < 20000; ++i) {
    std::string s(static_cast<std::size_t>(len(rng)), '\0');
    for (auto& c : s) c = static_cast<char>(byte(rng));
    const std::string clean = sanitize_text(s);
    ASSERT_NO_THROW((void)nlohmann::json(clean).dump()) << i;
    for (unsigned char c : clean) ASSERT_FALSE(c < 0x20 || c == 0x7F);
  }
}

TEST(FieldCheck, RejectsNonFiniteAndOutOfRange) {
  EXPECT_TRUE(FieldCheck().finite("x", 1.0, 10).angle("yaw", M_PI).ok());
  EXPECT_EQ(FieldCheck().finite("heading_rad", INFINITY, 10).why(), "heading_rad is inf");
  EXPECT_EQ(FieldCheck().finite("x_m", std::nan(""), 10).why(), "x_m is nan");
  EXPECT_EQ(FieldCheck().finite("x_m", 1e6, 1e5).why(), "x_m 1e+06 beyond +-100000");
  EXPECT_FALSE(FieldCheck().angle("yaw", 3.2).ok());
  EXPECT_FALSE(FieldCheck().angle("yaw", -INFINITY).ok());
  EXPECT_EQ(FieldCheck().within("progress", 1.5, 0, 1).why(), "progress 1.5 outside [0, 1]");
  // The first failure is the reason.
  EXPECT_EQ(FieldCheck().finite("a", NAN, 1).finite("b", INFINITY, 1).why(), "a is nan");
  EXPECT_EQ(FieldCheck().require(false, "why").why(), "why");
}

TEST(FieldCheck, Stamps) {
  const std::int64_t now = 100'000'000'000;
  EXPECT_TRUE(FieldCheck().stamp(now + 1'000'000'000, now, 5.0).ok());
  EXPECT_FALSE(FieldCheck().stamp(now + 86'400'000'000'000, now, 5.0).ok());  // one day ahead
  EXPECT_FALSE(FieldCheck().stamp(-1, now, 5.0).ok());
  EXPECT_TRUE(FieldCheck().stamp(now + 86'400'000'000'000, -1, 5.0).ok());  // no clock yet
}

TEST(Secrets, CompareAndDecode) {
  EXPECT_TRUE(same_secret("abc", "abc"));
  EXPECT_FALSE(same_secret("abc", "abd"));
  EXPECT_FALSE(same_secret("abc", "abcd"));
  EXPECT_EQ(base64_decode("dXNlcjpwYXNz").value_or("?"), "user:pass");
  EXPECT_EQ(base64_decode("YQ==").value_or("?"), "a");
  EXPECT_FALSE(base64_decode("a$b").has_value());
  const std::string t = random_hex(16);
  EXPECT_EQ(t.size(), 32u);
  EXPECT_NE(t, random_hex(16));
}

class AuthFile : public ::testing::Test {
 protected:
  std::string path = std::filesystem::temp_directory_path().string() + "/tp-web-auth-" +
                     std::to_string(::getpid());
  void write(const std::string& body, mode_t mode) {
    std::ofstream(path) << body;
    ::chmod(path.c_str(), mode);
  }
  void TearDown() override { std::filesystem::remove(path); }
};

TEST_F(AuthFile, ReadsLoginsAndTokens) {
  write("# operators\n\nalice:correct horse\ntok-0123456789abcdef\r\n", 0600);
  const AuthConfig a = load_auth_file(path);
  ASSERT_EQ(a.logins.size(), 1u);
  EXPECT_EQ(a.logins[0].user, "alice");
  EXPECT_EQ(a.logins[0].password, "correct horse");
  ASSERT_EQ(a.tokens.size(), 1u);
  EXPECT_EQ(a.tokens[0], "tok-0123456789abcdef");
  EXPECT_TRUE(a.accepts("Basic YWxpY2U6Y29ycmVjdCBob3JzZQ=="));  // alice:correct horse
  EXPECT_FALSE(a.accepts("Basic YWxpY2U6d3Jvbmc="));             // alice:wrong
  EXPECT_TRUE(a.accepts("Bearer tok-0123456789abcdef"));
  EXPECT_TRUE(a.accepts("bearer tok-0123456789abcdef"));
  EXPECT_FALSE(a.accepts("Bearer tok-0123456789abcdeX"));
  // A token as the Basic password, any user (what a browser can send).
  EXPECT_TRUE(a.accepts("Basic eDp0b2stMDEyMzQ1Njc4OWFiY2RlZg=="));  // x:tok-0123456789abcdef
  EXPECT_FALSE(a.accepts("Digest whatever"));
  EXPECT_FALSE(a.accepts(""));
}

TEST_F(AuthFile, RefusesAWorldReadableFile) {
  write("alice:correct horse\n", 0644);
  try {
    load_auth_file(path);
    FAIL() << "a world-readable auth file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("readable or writable by others"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
  }
}

TEST_F(AuthFile, RefusesBadContent) {
  write("alice:short\n", 0600);
  EXPECT_THROW(load_auth_file(path), std::runtime_error);
  write("# nothing\n\n", 0600);
  EXPECT_THROW(load_auth_file(path), std::runtime_error);
  write(":nouser-password\n", 0600);
  EXPECT_THROW(load_auth_file(path), std::runtime_error);
  write("a token with spaces\n", 0600);
  EXPECT_THROW(load_auth_file(path), std::runtime_error);
  EXPECT_THROW(load_auth_file(path + ".missing"), std::runtime_error);
}

TEST(Addresses, LoopbackAndWildcard) {
  for (const char* a :
       {"127.0.0.1", "127.1.2.3", "::1", "[::1]", "localhost", "LOCALHOST", "::ffff:127.0.0.1"})
    EXPECT_TRUE(is_loopback_address(a)) << a;
  for (const char* a : {"0.0.0.0", "192.168.1.2", "::", "example.com", "", "128.0.0.1"})
    EXPECT_FALSE(is_loopback_address(a)) << a;
  for (const char* a : {"0.0.0.0", "::", "[::]", ""}) EXPECT_TRUE(is_wildcard_address(a)) << a;
  EXPECT_FALSE(is_wildcard_address("127.0.0.1"));
}

RequestView get(const std::string& host) {
  RequestView r;
  r.method = "GET";
  r.host = host;
  return r;
}

RequestView good_post(const std::string& host, const std::string& token) {
  RequestView r;
  r.method = "POST";
  r.host = host;
  r.origin = "http://" + host;
  r.sec_fetch_site = "same-origin";
  r.token = token;
  r.content_type = "application/json; charset=utf-8";
  return r;
}

std::string reason(const std::optional<Refusal>& r) {
  return r ? r->reason : "accepted";
}

TEST(RequestGuard, HostMustNameThisServer) {
  const RequestGuard g("127.0.0.1", 8080, "", {}, "t0ken");
  EXPECT_EQ(reason(g.check(get("127.0.0.1:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("localhost:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("LocalHost:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("[::1]:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("evil.example:8080"))), "host");  // DNS rebinding
  EXPECT_EQ(reason(g.check(get("127.0.0.1:8081"))), "host");
  EXPECT_EQ(reason(g.check(get("127.0.0.1"))), "host");  // port 80
  EXPECT_EQ(reason(g.check(get("10.0.0.1:8080"))), "host");
  RequestView none;
  none.method = "GET";
  const auto r = g.check(none);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(r->reason, "host");
}

TEST(RequestGuard, WildcardBindAcceptsIpLiteralsAndNamedHosts) {
  const RequestGuard g("0.0.0.0", 8080, "station.local, ops.example:9000", {}, "t");
  EXPECT_EQ(reason(g.check(get("192.168.5.5:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("[fe80::1]:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("station.local:8080"))), "accepted");
  EXPECT_EQ(reason(g.check(get("ops.example:9000"))), "accepted");
  EXPECT_EQ(reason(g.check(get("evil.example:8080"))), "host");
  EXPECT_EQ(reason(g.check(get("192.168.5.5:9999"))), "host");
  EXPECT_EQ(reason(g.check(get("192.168.5.5"))), "host");
  const RequestGuard g80("127.0.0.1", 80, "", {}, "t");
  EXPECT_EQ(reason(g80.check(get("localhost"))), "accepted");
  EXPECT_EQ(reason(g80.check(get("localhost:80"))), "accepted");
}

TEST(RequestGuard, PostNeedsOriginTokenAndJson) {
  const std::string host = "127.0.0.1:8080";
  const RequestGuard g("127.0.0.1", 8080, "", {}, "s3ss10n");
  EXPECT_EQ(reason(g.check(good_post(host, "s3ss10n"))), "accepted");
  auto r = good_post(host, "s3ss10n");
  r.origin.reset();  // curl sends none
  r.sec_fetch_site.reset();
  EXPECT_EQ(reason(g.check(r)), "accepted");

  // The request of the issue: a foreign page, text/plain, no token.
  r = good_post(host, "");
  r.origin = "http://evil.example";
  r.sec_fetch_site.reset();
  r.token.reset();
  r.content_type = "text/plain";
  EXPECT_EQ(reason(g.check(r)), "origin");
  r.origin = "null";
  EXPECT_EQ(reason(g.check(r)), "origin");
  r.origin = "http://127.0.0.1:8080.evil.example";
  EXPECT_EQ(reason(g.check(r)), "origin");
  r.origin = "https://127.0.0.1:8080";
  EXPECT_EQ(reason(g.check(r)), "origin");

  r = good_post(host, "s3ss10n");
  r.sec_fetch_site = "cross-site";
  EXPECT_EQ(reason(g.check(r)), "cross_site");
  r.sec_fetch_site = "same-site";  // another port of localhost is same-site
  EXPECT_EQ(reason(g.check(r)), "cross_site");

  r = good_post(host, "s3ss10n");
  r.token.reset();
  EXPECT_EQ(reason(g.check(r)), "token");
  r.token = "wrong";
  EXPECT_EQ(reason(g.check(r)), "token");
  r.token = "";
  EXPECT_EQ(reason(g.check(r)), "token");

  r = good_post(host, "s3ss10n");
  r.content_type = "text/plain";
  const auto ct = g.check(r);
  ASSERT_TRUE(ct);
  EXPECT_EQ(ct->status, 415);
  r.content_type.reset();
  EXPECT_EQ(reason(g.check(r)), "content_type");
  r.content_type = "application/x-www-form-urlencoded";
  EXPECT_EQ(reason(g.check(r)), "content_type");
}

TEST(RequestGuard, CredentialsWhenAnAuthFileIsSet) {
  AuthConfig auth;
  auth.logins.push_back({"op", "correct-horse"});
  const RequestGuard g("0.0.0.0", 8080, "", auth, "t0k");
  const auto no = g.check(get("10.1.2.3:8080"));
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 401);
  EXPECT_EQ(no->reason, "auth");
  auto r = get("10.1.2.3:8080");
  r.authorization = "Basic b3A6Y29ycmVjdC1ob3JzZQ==";  // op:correct-horse
  EXPECT_EQ(reason(g.check(r)), "accepted");
  r.authorization = "Basic b3A6d3Jvbmc=";  // op:wrong
  EXPECT_EQ(reason(g.check(r)), "auth");
  // Credentials do not replace the session token on a POST.
  auto p = good_post("10.1.2.3:8080", "");
  p.authorization = "Basic b3A6Y29ycmVjdC1ob3JzZQ==";
  EXPECT_EQ(reason(g.check(p)), "token");
  p.token = "t0k";
  EXPECT_EQ(reason(g.check(p)), "accepted");
}

}  // namespace
}  // namespace tp::station::web
