// `demix params` and `demix collide`: bad input ends with one clear message and exit code 2;
// good input prints the documented JSON keys.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace {

struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(DEMIX_BINARY) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace

TEST(Cli, BadInputGivesExitCode2AndSaysWhatIsAllowed) {
  const std::pair<const char*, const char*> cases[] = {
      {"params --preset glass-medium --json", "allowed: glass-hard, glass-soft, thesis-hard, thesis-soft"},
      {"collide --preset glass-soft --d1 -0.002 --d2 0.002 --v 0.1 --json", "allowed: > 0"},
      {"collide --preset thesis-soft --d1 0.004 --d2 0.002 --v 0.1 --json", "allowed: 0.002, 0.003"},
      {"collide --preset glass-soft --d1 0.002 --d2 0.002 --v 0.5 --dt 1e-4 --json", "at least 8 are required"},
      {"collide --preset glass-soft --d1 0.002 --d2 0.002 --v -1 --json", "impact speed"},
      {"collide --preset glass-soft --d1 0.002 --d2 0.002 --v 0.1 --angle 95 --json", "0 <= angle < 90"},
      {"collide --preset glass-soft --d1 0.002 --v 0.1 --json", "--d2 is required"},
      {"collide --preset glass-soft --d1 0.002 --d2 0.002 --v 0.1 --integrator euler", "allowed: verlet, rk4"},
      {"collide --preset glass-soft --d1 abc --d2 0.002 --v 0.1", "d1"},
  };
  for (const auto& [args, expected] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
  }
}

TEST(Cli, CollideAndParamsPrintTheDocumentedKeys) {
  const Result c = run("collide --preset glass-soft --d1 0.002 --d2 0.003 --v 0.1 --angle 30 --json");
  ASSERT_EQ(c.code, 0) << c.out;
  for (const char* key :
       {"\"restitution\"", "\"contact_time\"", "\"max_overlap\"", "\"tangential_restitution\"", "\"omega_after\""}) {
    EXPECT_NE(c.out.find(key), std::string::npos) << key;
  }
  const Result p = run("params --preset thesis-soft --json");
  ASSERT_EQ(p.code, 0) << p.out;
  for (const char* key : {"\"pairs\"", "\"species\"", "\"diameter\"", "\"kn\"", "\"kt\"", "\"eta_n\"", "\"eta_t\"",
                          "\"mu\"", "\"alpha\"", "\"restitution\""}) {
    EXPECT_NE(p.out.find(key), std::string::npos) << key;
  }
  EXPECT_NE(p.out.find("1570000"), std::string::npos);  // Table 3.2 k_n of the 2 mm pair, verbatim
  // The shortest contact of the size distribution: two 2 mm spheres at the smallest radius.
  for (const char* key : {"\"shortest_contact\"", "\"steps_at_time_step\"", "2mm (R = 0.9 mm) on 2mm (R = 0.9 mm)"}) {
    EXPECT_NE(p.out.find(key), std::string::npos) << key;
  }
}
