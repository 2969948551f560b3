// The credentials of `chop serve` without the network: the tokens file's lines, the
// token lookup, and the check of an action's robot against a robot's credential (strict
// once a problem has several robots; with one, every robot credential controls it).
#include <gtest/gtest.h>

#include "serve/access.h"
#include "serve/credentials.h"

namespace chop::serve {
namespace {

const std::string TOKEN = "the-nurse-token-0123456789";

Credential robot(const std::string& name) {
  Credential c;
  c.role = Role::ROBOT;
  c.name = name;
  return c;
}

TEST(Credentials, Sha256IsOpenSslsOfTheToken) {
  EXPECT_EQ(hex(sha256("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2's example
  EXPECT_EQ(hashed_secret("abc"), "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Credentials, ATokenFindsItsCredentialAndNothingElseDoes) {
  std::vector<Diagnostic> warnings;
  Credentials c = parse_tokens("tokens", "caregiver nurse " + hashed_secret(TOKEN) + "\nviewer hall " + hashed_secret("hall-token-0123456789") + "\n", warnings);
  EXPECT_TRUE(warnings.empty());
  const Credential* nurse = c.find(TOKEN);
  ASSERT_NE(nurse, nullptr);
  EXPECT_EQ(nurse->role, Role::CAREGIVER);
  EXPECT_EQ(nurse->name, "nurse");
  EXPECT_EQ(nurse->origin, "tokens:1");
  EXPECT_EQ(c.find("hall-token-0123456789")->name, "hall");
  EXPECT_EQ(c.find(TOKEN + "x"), nullptr);
  EXPECT_EQ(c.find(""), nullptr);
  EXPECT_EQ(c.find(hashed_secret(TOKEN)), nullptr) << "the stored hash is no token";
}

TEST(Credentials, ABadLineIsAnErrorAtItsField) {
  std::vector<Diagnostic> warnings;
  try {
    parse_tokens("tokens", "# ok\nadmin root " + hashed_secret(TOKEN) + "\nviewer x sha256:12ab\n", warnings);
    FAIL() << "a short hash was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.diagnostic().line, 3u);
    EXPECT_EQ(e.diagnostic().column, 17u);
    EXPECT_EQ(e.diagnostic().message, "expected 64 hex digits after 'sha256:' (the SHA-256 of the token), found 4");
  }
}

TEST(Credentials, ANewCredentialsLineHoldsTheHashOfItsToken) {
  NewCredential n = new_credential(Role::ROBOT, "r1");
  EXPECT_EQ(n.token.size(), 64u);
  EXPECT_EQ(n.line, "robot r1 " + hashed_secret(n.token));
  EXPECT_NE(new_credential(Role::ROBOT, "r1").token, n.token);
  EXPECT_THROW(new_credential(Role::ROBOT, "r 1"), Error);
}

TEST(Access, EachRoleHasItsPermissions) {
  EXPECT_EQ(roles_that_may(Permission::ACTIONS), (std::vector<Role>{Role::ROBOT, Role::ADMIN}));
  EXPECT_EQ(roles_that_may(Permission::WORLD), (std::vector<Role>{Role::ROBOT, Role::CAREGIVER, Role::ADMIN}));
  EXPECT_EQ(roles_that_may(Permission::SUBMIT), (std::vector<Role>{Role::CAREGIVER, Role::ADMIN}));
  EXPECT_EQ(roles_that_may(Permission::CANCEL), (std::vector<Role>{Role::CAREGIVER, Role::ADMIN}));
  EXPECT_EQ(roles_that_may(Permission::READ), (std::vector<Role>{Role::CAREGIVER, Role::VIEWER, Role::ADMIN}));
}

TEST(Access, WithOneRobotEveryRobotCredentialControlsIt) {
  EXPECT_TRUE(controls_robot(robot("r1"), "", true));
  EXPECT_TRUE(controls_robot(robot("anything"), "r1", true));
  Credential nurse = robot("nurse");
  nurse.role = Role::CAREGIVER;
  EXPECT_FALSE(controls_robot(nurse, "", true)) << "a caregiver controls no robot";
}

TEST(Access, WithSeveralRobotsARobotControlsOnlyItself) {
  EXPECT_TRUE(controls_robot(robot("r1"), "r1", false));
  EXPECT_FALSE(controls_robot(robot("r1"), "r2", false));
  Credential admin = robot("boss");
  admin.role = Role::ADMIN;
  EXPECT_TRUE(controls_robot(admin, "r2", false));
}

}  // namespace
}  // namespace chop::serve
