#include "serve/access.h"

namespace chop::serve {

const char* permission_name(Permission p) {
  switch (p) {
    case Permission::READ: return "read";
    case Permission::SUBMIT: return "submit";
    case Permission::CANCEL: return "cancel";
    case Permission::WORLD: return "world";
    case Permission::ACTIONS: return "actions";
  }
  return "?";
}

bool role_may(Role role, Permission p) {
  switch (role) {
    case Role::ADMIN: return true;
    case Role::ROBOT: return p == Permission::ACTIONS || p == Permission::WORLD;
    case Role::CAREGIVER: return p != Permission::ACTIONS;
    case Role::VIEWER: return p == Permission::READ;
  }
  return false;
}

std::vector<Role> roles_that_may(Permission p) {
  std::vector<Role> out;
  for (Role r : {Role::ROBOT, Role::CAREGIVER, Role::VIEWER, Role::ADMIN})
    if (role_may(r, p)) out.push_back(r);
  return out;
}

std::vector<Permission> permissions_of(Role role) {
  std::vector<Permission> out;
  for (Permission p : {Permission::READ, Permission::SUBMIT, Permission::CANCEL, Permission::WORLD, Permission::ACTIONS})
    if (role_may(role, p)) out.push_back(p);
  return out;
}

bool controls_robot(const Credential& who, const std::string& robot, bool sole_robot) {
  if (who.role == Role::ADMIN) return true;
  if (who.role != Role::ROBOT) return false;
  return sole_robot || who.name == robot;
}

}  // namespace chop::serve
