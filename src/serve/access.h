// What each role may do in `chop serve` (docs/serve.md, "Roles"): the permissions a
// route needs, and the one check of an action's robot against a robot's credential.
#pragma once

#include <string>
#include <vector>

#include "serve/credentials.h"

namespace chop::serve {

enum class Permission {
  READ,     // GET the requests, plan, schedule, task kinds, events, the page
  SUBMIT,   // POST /requests
  CANCEL,   // DELETE /requests/{id}
  WORLD,    // POST /world
  ACTIONS,  // POST /actions/next, /actions/{id}/done, /actions/{id}/failed
};

const char* permission_name(Permission p);
bool role_may(Role role, Permission p);
// The roles that have `p`, in the order robot, caregiver, viewer, admin.
std::vector<Role> roles_that_may(Permission p);
// Every permission `role` has, in the order of the enum.
std::vector<Permission> permissions_of(Role role);

// Whether `who` may claim, report or fail the actions of the robot `robot`. An admin
// controls every robot; a robot's credential its own. While the problem has one robot
// (`sole_robot`), that robot is every robot credential's, whatever its name: today's
// problems name no robot in their actions. A problem with several robots makes it
// strict: the credential's name must be the action's robot.
bool controls_robot(const Credential& who, const std::string& robot, bool sole_robot);

}  // namespace chop::serve
