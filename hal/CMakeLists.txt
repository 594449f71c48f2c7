# HAL: abstract interfaces (header-only, built for host and target) and, on the host, the backends.
