// roam_goal_submit's argument checks and the ticket life cycle, through the C ABI. A solve
// takes ~0.5 s, far too slow to fuzz, so an accepted request is cancelled (or released) at
// once and waited for: what is fuzzed is validation, cancel, wait, pump and release, and the
// stale-ticket checks. Layout of an input (missing bytes read as zero):
//   byte  0      flags: 1 wrong struct_size, 2 desc NULL, 4 out_ticket NULL, 8 raw object id,
//                16 raw reference id, 32 a callback, 64 release instead of cancel + wait,
//                128 then poll/wait/cancel/release a raw ticket id
//   then u32 each: object, action, category, reference, seed, yaw_starts, threads, ticket
// Without flag 8 the object is (object % 3) the valid one, a destroyed one, or {0}.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_abi_common.h"

namespace {

struct Objects {
  roam_object valid{0};
  roam_object destroyed{0};
};

// A box-shaped stool of 512 points (seat 0.45 m high): enough for the encoder.
std::vector<float> StoolCloud() {
  std::vector<float> xyz;
  for (int i = 0; i < 16; ++i) {
    for (int k = 0; k < 16; ++k) {
      const float u = -0.25f + 0.5f * i / 15.0f, v = -0.25f + 0.5f * k / 15.0f;
      xyz.insert(xyz.end(), {u, 0.45f, v});                 // seat
      xyz.insert(xyz.end(), {u, 0.45f * k / 15.0f, -0.25f});  // front face
    }
  }
  return xyz;
}

const Objects& SharedObjects() {
  static const Objects objects = [] {
    roam_context* ctx = roam::fuzz::SharedContext();
    const std::vector<float> cloud = StoolCloud();
    roam_object_desc desc = roam_object_desc_default();
    desc.points = cloud.data();
    desc.point_count = static_cast<uint32_t>(cloud.size() / 3);
    Objects made;
    if (roam_object_create(ctx, &desc, &made.valid) != ROAM_OK ||
        roam_object_create(ctx, &desc, &made.destroyed) != ROAM_OK ||
        roam_object_destroy(ctx, made.destroyed) != ROAM_OK) {
      std::fprintf(stderr, "fuzz_goal_submit: cannot create the objects: %s\n", roam_context_last_error(ctx));
      std::abort();
    }
    return made;
  }();
  return objects;
}

struct CallbackLog {
  uint32_t calls = 0;
  uint32_t last_ticket = 0;
};

void OnGoal(roam_goal_ticket ticket, const roam_goal_result* result, void* user_data) {
  auto* log = static_cast<CallbackLog*>(user_data);
  if (result == nullptr || result->struct_size != sizeof(roam_goal_result)) std::abort();
  ++log->calls;
  log->last_ticket = ticket.id;
}

[[noreturn]] void Broken(const char* what, roam_result r) {
  std::fprintf(stderr, "fuzz invariant broken: %s (%s; last error: %s)\n", what, roam_result_string(r),
               roam_context_last_error(roam::fuzz::SharedContext()));
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The shipped bundle: submitting needs its built-in reference pairs.
  roam::fuzz::SharedContext(ROAM_FUZZ_DEFAULT_BUNDLE);
  SharedObjects();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  roam_context* ctx = roam::fuzz::SharedContext();
  const Objects& objects = SharedObjects();
  roam::fuzz::FieldReader in(data, size);
  const uint8_t flags = in.Take<uint8_t>();
  const uint32_t object_raw = in.Take<uint32_t>();
  roam_goal_desc desc = roam_goal_desc_default();
  desc.action = static_cast<roam_action>(in.Take<uint32_t>());
  desc.category = static_cast<roam_seat_category>(in.Take<int32_t>());
  const uint32_t reference_raw = in.Take<uint32_t>();
  desc.seed = in.Take<uint32_t>();
  desc.yaw_starts = in.Take<uint32_t>();
  desc.threads = in.Take<uint32_t>();
  const uint32_t ticket_raw = in.Take<uint32_t>();

  if (flags & 8) {
    desc.object.id = object_raw;
  } else {
    const roam_object choices[3] = {objects.valid, objects.destroyed, roam_object{0}};
    desc.object = choices[object_raw % 3];
  }
  if (flags & 16) desc.reference.id = reference_raw;
  CallbackLog log;
  if (flags & 32) {
    desc.callback = &OnGoal;
    desc.user_data = &log;
  }
  if (flags & 1) desc.struct_size ^= 8;

  roam_goal_ticket ticket{0xFFFFFFFFu};
  const roam_result r = roam_goal_submit(ctx, (flags & 2) ? nullptr : &desc, (flags & 4) ? nullptr : &ticket);
  roam::fuzz::CheckAbiError(ctx, r);
  if (r == ROAM_OK) {
    if (ticket.id == 0) Broken("accepted request without a ticket", r);
    if (flags & 64) {
      // Release cancels a pending request; its callback never fires, the handle is stale.
      if (roam_result rr = roam_goal_release(ctx, ticket); rr != ROAM_OK) Broken("release of a live ticket", rr);
    } else {
      if (roam_result rc = roam_goal_cancel(ctx, ticket); rc != ROAM_OK) Broken("cancel of a live ticket", rc);
      roam_goal_result result = roam_goal_result_default();
      // Cancel ends a queued request at once, a running one within one iteration.
      const roam_result rw = roam_goal_wait(ctx, ticket, 20000, &result);
      if (rw == ROAM_TIMEOUT || rw == ROAM_NOT_READY) Broken("a cancelled request did not end", rw);
      if (rw != result.status) Broken("wait's result and result.status differ", rw);
      if (rw != ROAM_OK && rw != ROAM_ERROR_CANCELLED && result.message[0] == '\0') Broken("failed request without message", rw);
      if (roam_result rc = roam_goal_cancel(ctx, ticket); rc != ROAM_OK) Broken("cancel is idempotent", rc);
      uint32_t fired = 0;
      if (roam_pump(ctx, 0, &fired) != ROAM_OK) Broken("pump", ROAM_ERROR_INTERNAL);
      const uint32_t expected = (flags & 32) ? 1 : 0;
      if (log.calls != expected || (expected && log.last_ticket != ticket.id)) Broken("one callback per ended ticket", rw);
      if (roam_result rr = roam_goal_release(ctx, ticket); rr != ROAM_OK) Broken("release of an ended ticket", rr);
    }
    if (roam_goal_poll(ctx, ticket, nullptr) != ROAM_ERROR_INVALID_HANDLE) Broken("poll of a released ticket", r);
    if (roam_goal_release(ctx, ticket) != ROAM_ERROR_INVALID_HANDLE) Broken("second release", r);
    uint32_t fired = 0;
    roam_pump(ctx, 0, &fired);
    if (fired != 0 || log.calls > 1) Broken("callback after release", r);
  } else {
    if (r > 0) Broken("submit answered a status", r);
    if (!(flags & 1) && !(flags & 2) && !(flags & 4) && ticket.id != 0) Broken("refused request left a ticket", r);
  }

  if (flags & 128) {
    // No ticket is live now, so any id is stale or zero, and every call must say so.
    const roam_goal_ticket raw{ticket_raw};
    roam_goal_result result = roam_goal_result_default();
    if (roam_goal_poll(ctx, raw, &result) != ROAM_ERROR_INVALID_HANDLE) Broken("poll of a raw ticket", r);
    if (roam_goal_wait(ctx, raw, 0, &result) != ROAM_ERROR_INVALID_HANDLE) Broken("wait on a raw ticket", r);
    if (roam_goal_cancel(ctx, raw) != ROAM_ERROR_INVALID_HANDLE) Broken("cancel of a raw ticket", r);
    if (roam_goal_release(ctx, raw) != ROAM_ERROR_INVALID_HANDLE) Broken("release of a raw ticket", r);
  }
  return 0;
}
