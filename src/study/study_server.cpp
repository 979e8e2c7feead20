#include "study/study_server.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <fstream>
#include <thread>

#include "core/error.hpp"
#include "study/byte_range.hpp"
#include "study/study_pages.hpp"

namespace lasyn {
namespace {

constexpr const char* kSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; media-src 'self'; "
    "img-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'none'; "
    "frame-ancestors 'none'; form-action 'self'";

template <typename Json>
void send_json(httplib::Response& res, const Json& body, int status = 200) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void add_security_headers(httplib::Response& res) {
  res.set_header("Content-Security-Policy", kSecurityPolicy);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("X-Frame-Options", "DENY");
  res.set_header("Cross-Origin-Opener-Policy", "same-origin");
  if (!res.has_header("Cache-Control")) res.set_header("Cache-Control", "no-store");
}

// The token, from the page's header, the URL, or the cookie, in that order.
std::string token_of(const httplib::Request& req) {
  if (req.has_header("X-Lasyn-Token")) return req.get_header_value("X-Lasyn-Token");
  if (req.has_param("t")) return req.get_param_value("t");
  const std::string cookies = req.get_header_value("Cookie");
  for (std::size_t at = cookies.find("lasyn_token="); at != std::string::npos;
       at = cookies.find("lasyn_token=", at + 1)) {
    if (at == 0 || cookies[at - 1] == ' ' || cookies[at - 1] == ';')
      return cookies.substr(at + 12, cookies.find(';', at) - at - 12);
  }
  return {};
}

// A cross-site page can post a form, but not a JSON body without the browser asking first.
void require_json(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0)
    throw RequestError(415, "the request body must be application/json");
}

// Debian's cpp-httplib listens with a backlog of 5 connections: a class of participants
// starting at once would see refused or stalled connections. Linux takes a second listen() on
// the bound socket as a new backlog.
class BackloggedServer : public httplib::Server {
 public:
  void widen_backlog() {
    if (::listen(svr_sock_, SOMAXCONN) != 0)
      throw Error("cannot set the server's connection backlog");
  }
};

}  // namespace

struct StudyServer::Impl {
  StudyStore& store;
  StudyServerOptions options;
  BackloggedServer http;

  Impl(StudyStore& s, const StudyServerOptions& o) : store(s), options(o) {
    routes();
    http.set_payload_max_length(static_cast<std::size_t>(store.design().max_request_bytes));
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
          try {
            std::rethrow_exception(error);
          } catch (const RequestError& e) {
            send_json(res, nlohmann::json{{"error", e.what()}}, e.status());
          } catch (const std::exception& e) {
            // The message goes to the server's log; the participant learns only that it failed.
            fmt::print(stderr, "lasyn study serve: error: {}\n", e.what());
            send_json(res, nlohmann::json{{"error", "the server failed; please try again"}}, 500);
          }
        });
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      const char* what = res.status == 404   ? "not found"
                         : res.status == 413 ? "the request is too large"
                         : res.status == 416 ? "the range is not within the video"
                                             : "bad request";
      send_json(res, nlohmann::json{{"error", what}}, res.status);
    });
    http.set_post_routing_handler(
        [](const httplib::Request&, httplib::Response& res) { add_security_headers(res); });
    const unsigned threads =
        options.threads ? options.threads : 8 * std::max(1u, std::thread::hardware_concurrency());
    http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  }

  nlohmann::json state_of(std::int64_t participant) {
    return {{"state", store.state(participant)}};
  }

  template <typename Parse, typename Apply>
  void post(const char* path, Parse parse, Apply apply) {
    http.Post(path, [this, parse, apply](const httplib::Request& req, httplib::Response& res) {
      require_json(req);
      const std::int64_t participant = store.participant(token_of(req));
      apply(participant, parse(req.body));
      send_json(res, state_of(participant));
    });
  }

  void routes() {
    for (const StudyPage& page : study_pages()) {
      http.Get(std::string(page.path), [page](const httplib::Request&, httplib::Response& res) {
        res.set_content(page.body.data(), page.body.size(), std::string(page.content_type).c_str());
      });
    }
    http.Get("/api/design", [this](const httplib::Request&, httplib::Response& res) {
      send_json(res, public_study_design_json(store.design()));
    });
    http.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
      send_json(res, state_of(store.participant(token_of(req))));
    });
    http.Post("/api/start", [this](const httplib::Request& req, httplib::Response& res) {
      require_json(req);
      const StartRequest start = parse_start_request(req.body);
      const std::string token =
          store.start(start, token_of(req), req.get_header_value("User-Agent"));
      res.set_header("Set-Cookie", "lasyn_token=" + token +
                                       "; Path=/; HttpOnly; SameSite=Strict; Max-Age=2592000");
      send_json(res,
                nlohmann::json{{"token", token}, {"state", store.state(store.participant(token))}});
    });
    const StudyDesign& design = store.design();
    post(
        "/api/questionnaire",
        [&design](const std::string& body) { return parse_questionnaire_request(body, design); },
        [this](std::int64_t p, const QuestionnaireRequest& r) { store.answer(p, r); });
    post(
        "/api/instructions", [](const std::string& body) { return parse_empty_request(body); },
        [this](std::int64_t p, EmptyRequest) { store.finish_instructions(p); });
    post(
        "/api/event", [](const std::string& body) { return parse_video_event_request(body); },
        [this](std::int64_t p, const VideoEventRequest& r) { store.record_event(p, r); });
    post(
        "/api/rating",
        [&design](const std::string& body) { return parse_rating_request(body, design); },
        [this](std::int64_t p, const RatingRequest& r) { store.rate(p, r); });
    http.Get(R"(/video/([0-9a-f]{16}))", [this](const httplib::Request& req,
                                                httplib::Response& res) { serve_video(req, res); });
  }

  void serve_video(const httplib::Request& req, httplib::Response& res) {
    const VideoFile video = store.video(store.participant(token_of(req)), req.matches[1].str());
    const ByteRange range = resolve_byte_range(req.get_header_value("Range"), video.bytes);
    // Taken over from the library, which would otherwise apply the ranges again (byte_range.hpp
    // says why). The request object is the server's own, not a const one.
    const_cast<httplib::Request&>(req).ranges.clear();
    res.set_header("Accept-Ranges", "bytes");
    // The same bytes for the whole study: the browser may keep them for the session.
    res.set_header("Cache-Control", "private, max-age=3600");
    if (range.kind == ByteRange::Kind::unsatisfiable) {
      res.status = 416;
      res.set_header("Content-Range", fmt::format("bytes */{}", video.bytes));
      res.set_content("", "text/plain");
      return;
    }
    std::uint64_t first = 0, length = video.bytes;
    if (range.kind == ByteRange::Kind::partial) {
      res.status = 206;
      first = range.first;
      length = range.last - range.first + 1;
      res.set_header("Content-Range",
                     fmt::format("bytes {}-{}/{}", range.first, range.last, video.bytes));
    }
    auto file = std::make_shared<std::ifstream>(video.path, std::ios::binary);
    if (!*file) throw Error(video.path.string(), "cannot be read");
    res.set_content_provider(
        length, "video/mp4",
        [file, first](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
          char buffer[64 * 1024];
          file->seekg(static_cast<std::streamoff>(first + offset));
          file->read(buffer, static_cast<std::streamsize>(std::min(length, sizeof buffer)));
          return file->gcount() > 0 && sink.write(buffer, static_cast<std::size_t>(file->gcount()));
        });
  }
};

StudyServer::StudyServer(StudyStore& store, const StudyServerOptions& options)
    : impl_(std::make_unique<Impl>(store, options)) {}

StudyServer::~StudyServer() = default;

int StudyServer::bind() {
  const StudyServerOptions& o = impl_->options;
  if (o.port == 0) {
    const int port = impl_->http.bind_to_any_port(o.host);
    if (port < 0) throw Error(fmt::format("cannot listen on {}", o.host));
    impl_->http.widen_backlog();
    return port;
  }
  if (!impl_->http.bind_to_port(o.host, o.port))
    throw Error(fmt::format("cannot listen on {}:{} (in use, or not an address of this machine?)",
                            o.host, o.port));
  impl_->http.widen_backlog();
  return o.port;
}

void StudyServer::run() { impl_->http.listen_after_bind(); }

void StudyServer::stop() { impl_->http.stop(); }

}  // namespace lasyn
