# Host-only CAN backends (SocketCAN, UDP multicast, in-process), chosen at run time by a bus URI.
