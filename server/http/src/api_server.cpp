#include "floatarm/server/http/api_server.hpp"

#include <httplib.h>

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "connection_front.hpp"
#include "httplib_router.hpp"
#include "floatarm/server/codec/api_documents.hpp"
#include "floatarm/server/codec/heuristics_documents.hpp"
#include "floatarm/server/codec/openapi_document.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/server/http/error_response.hpp"
#include "floatarm/server/http/query.hpp"
#include "openapi_text.hpp"
#include "request_guards.hpp"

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

void reply_error(httplib::Response& response, int status, const std::string& message, const std::string& field) {
  reply(response, status, codec::error_document(message, field));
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
      reply_error(response, http_status(e.kind()), e.what(), e.field());
    } catch (const std::exception& e) {
      reply_error(response, 500, std::string("internal error: ") + e.what(), "");
    }
  };
}

// A route that takes the query parameters `known` only (check_query_names).
template <class Route>
httplib::Server::Handler guarded(std::initializer_list<std::string_view> known, Route route) {
  return guarded([known = std::vector<std::string_view>(known), route](const httplib::Request& request,
                                                                       httplib::Response& response) {
    check_query_names(request, known);
    route(request, response);
  });
}

std::string default_error_message(int status) {
  switch (status) {
    case 400: return "bad request: the HTTP request could not be read";
    case 404: return "no such resource";
    case 405: return "method not allowed";
    case 413: return "the request body is too large";
    default: return "HTTP error " + std::to_string(status);
  }
}

FrontOptions front_options(const HttpOptions& options) {
  FrontOptions front;
  front.framing.max_body_bytes = options.max_body_bytes;
  front.request_timeout = std::chrono::milliseconds(static_cast<long long>(options.request_timeout_s * 1000.0));
  front.max_connections_per_client = options.max_connections_per_client;
  front.handler_threads = options.http_threads;
  front.when_idle = options.when_idle;
  return front;
}

}  // namespace

struct ApiServer::Impl {
  service::Service& service;
  HttpOptions options;
  HttplibRouter router;
  ConnectionFront front;
  // The contract with the study tables' lists filled in (openapi_document.hpp).
  const std::string openapi = codec::openapi_document(kOpenApiText);

  Impl(service::Service& s, HttpOptions o)
      : service(s),
        options(std::move(o)),
        front(front_options(options),
              [this](std::string_view request, const Peer& peer, bool close_requested) {
                return router.handle(request, peer, close_requested);
              },
              [](int status, const std::string& message, const std::string& field) {
                return refusal_response(status, codec::error_document(message, field));
              }) {}

  void configure();
  void add_job_routes();
  void add_sweep_routes();
  void add_study_routes();
};

void ApiServer::Impl::configure() {
  router.set_payload_max_length(options.max_body_bytes);
  // What httplib announces in its Keep-Alive header: the front's behaviour.
  router.set_keep_alive_timeout(2);
  router.set_keep_alive_max_count(FrontOptions{}.max_requests_per_connection);

  router.set_pre_routing_handler([this](const httplib::Request& request, httplib::Response& response) {
    if (const std::optional<Refusal> refused = refuse_hostile_request(request, options)) {
      response.status = refused->status;
      if (refused->status == 401) response.set_header("WWW-Authenticate", "Bearer");
      response.set_content(codec::error_document(refused->message, refused->field), kJson);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  if (!options.cors_origin.empty()) {
    router.set_post_routing_handler([this](const httplib::Request&, httplib::Response& response) {
      response.set_header("Access-Control-Allow-Origin", options.cors_origin);
      response.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Idempotency-Key");
      response.set_header("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
      response.set_header("Access-Control-Expose-Headers", "Location, Idempotent-Replayed");
    });
    router.Options(R"(/api/v1/.*)", [](const httplib::Request&, httplib::Response& response) {
      response.status = 204;
    });
  }
  router.set_error_handler([](const httplib::Request&, httplib::Response& response) {
    if (response.body.empty()) response.set_content(codec::error_document(default_error_message(response.status), ""), kJson);
  });

  router.Get("/api/v1/health", guarded({}, [this](const httplib::Request&, httplib::Response& response) {
               reply(response, 200, codec::health_document(service.health()));
             }));
  router.Get("/api/v1/workers", guarded({}, [this](const httplib::Request&, httplib::Response& response) {
               reply(response, 200,
                     codec::workers_document(service.processes(true), service.store_backend(), service.lease_ms(),
                                             store::now_ms()));
             }));
  router.Get("/api/v1/openapi.json", guarded({}, [this](const httplib::Request&, httplib::Response& response) {
               response.set_content(openapi, kJson);
             }));
  router.Get("/api/v1/coefficients", guarded({}, [this](const httplib::Request&, httplib::Response& response) {
               reply(response, 200, codec::coefficients_document(service.coefficient_tables()));
             }));
  router.Post("/api/v1/heuristics", guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::encode_heuristics(service.heuristics(request.body)));
              }));
  add_job_routes();
  add_sweep_routes();
  add_study_routes();

  // The dashboard: files from the web root only (httplib refuses paths with
  // "..", the guards refuse control bytes such as %00, and "/" serves index.html).
  if (!options.web_root.empty() && !router.set_mount_point("/", options.web_root)) {
    throw std::runtime_error("--web-root " + options.web_root + ": not a folder");
  }
}

// A POST that creates a job, sweep or study: the body and the request's
// Idempotency-Key, if it has one, go to the service; a replay of an earlier
// request under the key says so in Idempotent-Replayed.
template <class Submit>
httplib::Server::Handler submission(Submit submit) {
  return guarded({}, [submit](const httplib::Request& request, httplib::Response& response) {
    constexpr const char* kKey = "Idempotency-Key";
    if (request.get_header_value_count(kKey) > 1) {
      throw ServiceError(ErrorKind::Malformed, std::string(kKey) + ": give one key, not several", kKey);
    }
    std::optional<std::string> key;
    if (request.has_header(kKey)) key = request.get_header_value(kKey);
    const codec::Submitted submitted = submit(request.body, key);
    response.set_header("Location", submitted.location());
    if (submitted.replayed) response.set_header("Idempotent-Replayed", "true");
    reply(response, 202, codec::submitted_document(submitted));
  });
}

void ApiServer::Impl::add_job_routes() {
  router.Post("/api/v1/jobs", submission([this](const std::string& body, const auto& key) { return service.submit_job(body, key); }));
  router.Get("/api/v1/jobs", guarded({"state", "limit", "offset"}, [this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200, codec::jobs_document(service.jobs(query_state(request), page), page));
             }));
  router.Get(R"(/api/v1/jobs/(\d+))", guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::job_document(service.job(path_id(request)), true));
             }));
  router.Get(R"(/api/v1/jobs/(\d+)/trajectory)",
             guarded({"format"}, [this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t id = path_id(request);
               if (wants_csv(request)) {
                 reply_csv(response, codec::trajectory_csv(service.job_trajectory(id)),
                           "job-" + std::to_string(id) + "-trajectory.csv");
               } else {
                 reply(response, 200, service.job_trajectory(id));
               }
             }));
  router.Post(R"(/api/v1/jobs/(\d+)/cancel)",
              guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::job_document(service.cancel_job(path_id(request)), true));
              }));
}

void ApiServer::Impl::add_sweep_routes() {
  router.Post("/api/v1/sweeps", submission([this](const std::string& body, const auto& key) { return service.submit_sweep(body, key); }));
  router.Get("/api/v1/sweeps", guarded({"state", "study", "limit", "offset"}, [this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200,
                     codec::sweeps_document(service.sweeps(query_state(request), page, query_integer(request, "study")), page));
             }));
  router.Get(R"(/api/v1/sweeps/(\d+))", guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::sweep_document(service.sweep(path_id(request))));
             }));
  router.Get(R"(/api/v1/sweeps/(\d+)/results)",
             guarded({"state", "mass_ratio", "target_x", "target_y", "schedule", "limit", "offset", "format"}, [this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t id = path_id(request);
               store::PointFilter filter;
               filter.state = query_state(request);
               filter.mass_ratio = query_number(request, "mass_ratio");
               filter.target_x_m = query_number(request, "target_x");
               filter.target_y_m = query_number(request, "target_y");
               if (const auto schedule = query_integer(request, "schedule")) {
                 // -1 is the base scenario's own schedule (no schedules axis).
                 if (*schedule < -1 || *schedule > std::numeric_limits<int>::max()) {
                   throw ServiceError(ErrorKind::Invalid,
                                      "schedule: must be a schedule index >= 0, or -1 for the base's schedule",
                                      "schedule");
                 }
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
  router.Post(R"(/api/v1/sweeps/(\d+)/cancel)",
              guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::sweep_document(service.cancel_sweep(path_id(request))));
              }));
}

void ApiServer::Impl::add_study_routes() {
  router.Post("/api/v1/studies", submission([this](const std::string& body, const auto& key) { return service.submit_study(body, key); }));
  router.Post("/api/v1/studies/cost", guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::study_cost_document(service.study_cost(request.body)));
              }));
  router.Get("/api/v1/studies", guarded({"state", "limit", "offset"}, [this](const httplib::Request& request, httplib::Response& response) {
               const store::Page page = query_page(request);
               reply(response, 200, codec::studies_document(service.studies(query_state(request), page), page));
             }));
  router.Get(R"(/api/v1/studies/(\d+))", guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
               reply(response, 200, codec::study_document(service.study(path_id(request)), true));
             }));
  router.Get(R"(/api/v1/studies/(\d+)/evaluations)",
             guarded({"after", "limit"}, [this](const httplib::Request& request, httplib::Response& response) {
               const std::int64_t after = query_integer(request, "after").value_or(-1);
               const store::Page page = query_page(request, 10000);
               const std::uint64_t limit = request.has_param("limit") ? page.limit : 1000;
               reply(response, 200,
                     codec::study_evaluations_document(service.study_evaluations(path_id(request), after, limit)));
             }));
  router.Post(R"(/api/v1/studies/(\d+)/cancel)",
              guarded({}, [this](const httplib::Request& request, httplib::Response& response) {
                reply(response, 200, codec::study_document(service.cancel_study(path_id(request)), false));
              }));
}

ApiServer::ApiServer(service::Service& service, HttpOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {
  impl_->configure();
}

ApiServer::~ApiServer() = default;

int ApiServer::bind() { return impl_->front.bind(impl_->options.host, impl_->options.port); }

void ApiServer::serve() { impl_->front.run(); }

void ApiServer::stop() { impl_->front.stop(); }

}  // namespace floatarm::server::http
