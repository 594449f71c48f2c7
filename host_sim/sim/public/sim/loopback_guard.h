// Multicast may only leave a process inside a network namespace that has nothing but lo (the project's network
// safety rule): every program that opens a udp: bus asks this first.
#pragma once

#include <string>

namespace cdpr::sim {

// "" when `bus_uri` is not udp: or this namespace has only lo; else why the bus is refused, naming the other
// interfaces and `program`'s way to a private namespace (`how`).
std::string RefuseUdpOutsidePrivateNamespace(const std::string& bus_uri, const std::string& how);

}  // namespace cdpr::sim
