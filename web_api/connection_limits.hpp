// The limits a shared server puts on HTTP connections: open connections in
// all and per client address (503 beyond), deadlines for a request's head
// and body (408), for an idle keep-alive connection (closed), and the size of
// a request head (431). web_api/connection_park.* enforces them.
#pragma once

#include <cstddef>

namespace plansim::web_api {

struct ConnectionLimits {
    std::size_t max_connections = 1024;     // open at once; beyond, 503 and close
    std::size_t max_per_client = 128;       // from one address; beyond, 503 and close
    double head_timeout_s = 10;             // a request's first byte to the end of its head; beyond, 408
    double body_timeout_s = 30;             // the end of the head to the end of the body; beyond, 408
    double idle_timeout_s = 5;              // a keep-alive connection waiting for its next request; closed
    std::size_t max_head_bytes = 64 << 10;  // beyond, 431
    std::size_t max_body_bytes = 5 << 20;   // bodies up to this wait in the park
};

}  // namespace plansim::web_api
