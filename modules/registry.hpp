#pragma once
#include "engine/module.hpp"

namespace rb {
/// Every physics module the application offers, one line each in registry.cpp, in the order
/// they are built and their tasks attached.
const ModuleRegistry& module_registry();
}  // namespace rb
