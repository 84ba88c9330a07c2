#include "floatarm/server/http/api_server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <stdexcept>

#include "floatarm/server/codec/api_documents.hpp"
#include "floatarm/server/codec/heuristics_documents.hpp"
#include "floatarm/server/codec/openapi_document.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/server/http/error_response.hpp"
#include "floatarm/server/http/query.hpp"
#include "openapi_text.hpp"

namespace floatarm::server::http {
namespace {

using service::ErrorKind;
using service::ServiceError;

constexpr const char* kJson = "application/json";

// `body` is a JSON document the codec wrote.
void reply(httplib::Response& response, int status, const std::string& body) {
  response.status = status;
  response.set_content(body, kJson);
}

void reply_csv(httplib::Response& response, const std::string& body, const std::string& filename) {
  response.status = 200;
  response.set_header("Content-Disposition", "attachment; filename=\"" + filename + "\"");
  response.set_content(body, "text/csv");
}

// Every route runs inside this: a domain error becomes its status and the
// JSON error body; anything else is a 500 that still names what happened.
template <class Route>
httplib::Server::Handler guarded(Route route) {
  return [route](const httplib::Request& request, httplib::Response& response) {
    try {
      route(request, response);
    } catch (const ServiceError& e) {
      response.status = http_status(e.kind());
      response.set_content(codec::error_document(e.what(), e.field()), kJson);
    } catch (const std::exception& e) {
      response.status = 500;
      response.set_content(codec::error_document(std::string("internal error: ") + e.what(), ""), kJson);
    }
  };
}

// Constant-time comparison, so the token cannot be guessed byte by byte from timings.
bool same_secret(const std::string& given, const std::string& expected) {
  unsigned char difference = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    difference |= static_cast<unsigned char>(given[i] ^ expected[i % std::max<std::size_t>(1, expected.size())]);
  }
  return difference == 0;
}

std::string default_error_message(int status) {
  switch (status) {
    case 400: return "bad request: the HTTP request could not be read (a POST needs a Content-Length, even 0)";
    case 404: return "no such resource";
    case 405: return "method not allowed";
    case 413: return "the request body is too large";
    default: return "HTTP error " + std::to_string(status);
  }
}

}  // namespace

struct ApiServer::Impl {
  service::Service& service;
  HttpOptions options;
  httplib::Server server;
  int listen_socket = -1;
  // The contract with the study tables' lists filled in (openapi_document.hpp).
  const std::string openapi = codec::openapi_document(kOpenApiText);

  Impl(service::Service& s, HttpOptions o) : service(s), options(std::move(o)) {}

  void configure();
  void add_job_routes();
  void add_sweep_routes();
  void add_study_routes();
};

void ApiServer::Impl::configure() {
  const unsigned threads = options.http_threads;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // httplib's default options set SO_REUSEPORT, which lets a second server
  // bind the same port and take half its connections: only SO_REUSEADDR here
  // (a restart may rebind at once), so a port in use is an error. The socket
  // is kept to widen its listen backlog after bind (see bind()).
  server.set_socket_options([this](int socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    listen_socket = socket;
  });
  server.set_payload_max_length(options.max_body_bytes);
  server.set_keep_alive_max_count(1000);
  // Replies are small and written in pieces (headers, body): without
  // TCP_NODELAY, Nagle's algorithm meets the client's delayed ACK and a
  // request can wait 40 ms for nothing.
  server.set_tcp_nodelay(true);
  // An idle keep-alive connection holds a pool thread, and stop() waits for
  // it: two seconds keeps a shutdown prompt and the pool free.
  server.set_keep_alive_timeout(2);

  server.set_pre_routing_handler([this](const httplib::Request& request, httplib::Response& response) {
    // A configured token guards every mutation; reads, and the pure
    // computation of /heuristics, stay open.
    if (!options.token.empty() && request.method == "POST" && request.path != "/api/v1/heuristics") {
      const std::string header = request.get_header_value("Authorization");
      const std::string prefix = "Bearer ";
      if (!header.starts_with(prefix) || !same_secret(header.substr(prefix.size()), options.token)) {
        response.status = 401;
        response.set_header("WWW-Authenticate", "Bearer");
        // The body was not read: close, or its bytes would be taken for the next request.
        response.set_header("Connection", "close");
        response.set_content(
            codec::error_document("a bearer token is required for this request (Authorization: Bearer <token>)", ""),
            kJson);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  if (!options.cors_origin.empty()) {
    server.set_post_routing_handler([this](const httplib::Request&, httplib::Response& response) {
      response.set_header("Access-Control-Allow-Origin", options.cors_origin);
      response.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type");
      response.set_header("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
    });
    server.Options(R"(/api/v1/.*)", [](const httplib::Request&, httplib::Response& response) {
      response.status = 204;
    });
  }
  server.set_error_handler([](const httplib::Request&, httplib::Response& response) {
    if (response.body.empty()) response.set_content(codec::error_document(default_error_message(response.status), ""), kJson);
  });

  server.Get("/api/v1/health", guarded([this](const httplib::Request&, httplib::Response& response) {
               reply(response, 200, codec::health_document(service.health()));
             }));
  server.Get("/api/v1/openapi.json", [this](const httplib::Request&, httplib::Response& response) {
    response.set_content(openapi, kJson);
  });
  server.Get("/api/v1/coefficients", guarded([this](const httplib::Request&, httplib::Response& response) {
               reply(response, 200, codec::coefficients_document(service.coefficient_tables()));
             }));
  server.Post("/api/v1/heuristics", guarded([this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::encode_heuristics(service.heuristics(request.body)));
              }));
  add_job_routes();
  add_sweep_routes();
  add_study_routes();

  // The dashboard: files from the web root only (httplib refuses paths with
  // "..", and "/" serves index.html).
  if (!options.web_root.empty() && !server.set_mount_point("/", options.web_root)) {
    throw std::runtime_error("--web-root " + options.web_root + ": not a folder");
  }
}

template <class Submit>
httplib::Server::Handler submission(Submit submit) {
  return guarded([submit](const httplib::Request& request, httplib::Response& response) {
    const codec::Submitted submitted = submit(request.body);
    response.set_header("Location", submitted.location());
    reply(response, 202, codec::submitted_document(submitted));
  });
}

void ApiServer::Impl::add_job_routes() {
  server.Post("/api/v1/jobs", submission([this](const std::string& body) { return service.submit_job(body); }));
  server.Get("/api/v1/jobs", guarded([this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200, codec::jobs_document(service.jobs(query_state(request), page), page));
             }));
  server.Get(R"(/api/v1/jobs/(\d+))", guarded([this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::job_document(service.job(path_id(request)), true));
             }));
  server.Get(R"(/api/v1/jobs/(\d+)/trajectory)",
             guarded([this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t id = path_id(request);
               if (wants_csv(request)) {
                 reply_csv(response, codec::trajectory_csv(service.job_trajectory(id)),
                           "job-" + std::to_string(id) + "-trajectory.csv");
               } else {
                 reply(response, 200, service.job_trajectory(id));
               }
             }));
  server.Post(R"(/api/v1/jobs/(\d+)/cancel)",
              guarded([this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::job_document(service.cancel_job(path_id(request)), true));
              }));
}

void ApiServer::Impl::add_sweep_routes() {
  server.Post("/api/v1/sweeps", submission([this](const std::string& body) { return service.submit_sweep(body); }));
  server.Get("/api/v1/sweeps", guarded([this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200, codec::sweeps_document(service.sweeps(query_state(request), page), page));
             }));
  server.Get(R"(/api/v1/sweeps/(\d+))", guarded([this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::sweep_document(service.sweep(path_id(request))));
             }));
  server.Get(R"(/api/v1/sweeps/(\d+)/results)",
             guarded([this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t id = path_id(request);
               store::PointFilter filter;
               filter.state = query_state(request);
               filter.mass_ratio = query_number(request, "mass_ratio");
               filter.target_x_m = query_number(request, "target_x");
               filter.target_y_m = query_number(request, "target_y");
               if (const auto schedule = query_integer(request, "schedule")) {
                 filter.schedule_index = static_cast<int>(*schedule);
               }
               if (wants_csv(request)) {
                 // CSV is a download: every matching point unless a page is asked for.
                 const std::uint64_t all = service.limits().max_sweep_points;
                 store::Page page = query_page(request, all);
                 if (!request.has_param("limit")) page.limit = all;
                 reply_csv(response, codec::sweep_results_csv(service.sweep_results(id, filter, page)),
                           "sweep-" + std::to_string(id) + "-results.csv");
               } else {
                 reply(response, 200,
                       codec::sweep_results_document(service.sweep_results(id, filter, query_page(request))));
               }
             }));
  server.Post(R"(/api/v1/sweeps/(\d+)/cancel)",
              guarded([this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::sweep_document(service.cancel_sweep(path_id(request))));
              }));
}

void ApiServer::Impl::add_study_routes() {
  server.Post("/api/v1/studies", submission([this](const std::string& body) { return service.submit_study(body); }));
  server.Get("/api/v1/studies", guarded([this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200, codec::studies_document(service.studies(query_state(request), page), page));
             }));
  server.Get(R"(/api/v1/studies/(\d+))", guarded([this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::study_document(service.study(path_id(request)), true));
             }));
  server.Get(R"(/api/v1/studies/(\d+)/evaluations)",
             guarded([this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t after = query_integer(request, "after").value_or(-1);
               const store::Page page = query_page(request, 10000);
               const std::uint64_t limit = request.has_param("limit") ? page.limit : 1000;
               reply(response, 200,
                     codec::study_evaluations_document(service.study_evaluations(path_id(request), after, limit)));
             }));
  server.Post(R"(/api/v1/studies/(\d+)/cancel)",
              guarded([this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::study_document(service.cancel_study(path_id(request)), false));
              }));
}

ApiServer::ApiServer(service::Service& service, HttpOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {
  impl_->configure();
}

ApiServer::~ApiServer() = default;

int ApiServer::bind() {
  const HttpOptions& o = impl_->options;
  const int port = o.port == 0 ? impl_->server.bind_to_any_port(o.host)
                               : (impl_->server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port <= 0) {
    throw std::runtime_error("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                             " (address in use or not available)");
  }
  // httplib listens with a backlog of 5: 32 clients connecting at once
  // overflow it, and a dropped SYN is retried after 1 s. Listening again on
  // the bound socket only changes the backlog.
  if (impl_->listen_socket >= 0) ::listen(impl_->listen_socket, SOMAXCONN);
  return port;
}

void ApiServer::serve() { impl_->server.listen_after_bind(); }

void ApiServer::stop() { impl_->server.stop(); }

}  // namespace floatarm::server::http
