/*
 * roam.h — the whole public C ABI of the ROAM SDK (C99, also valid C++).
 *
 * Rules every function here follows (docs/abi.md explains them):
 *  - names start with roam_ / ROAM_; no STL, exceptions or va_list cross this boundary;
 *  - descriptor structs start with `struct_size`; zero-initialised fields mean "default";
 *    fill them with the static inline roam_*_default() helpers below, which capture this
 *    header's sizes and ABI version at compile time;
 *  - results: 0 ok, > 0 a status (not ready, timeout), < 0 an error; after an error the
 *    context's roam_context_last_error() says what went wrong;
 *  - objects owned by a context are typed handles {uint32_t id}: index + generation, 0 is
 *    never valid, a destroyed (stale) handle is detected and rejected;
 *  - THREADS: a context is externally synchronised: any thread may call a function on it,
 *    but only one thread at a time. Functions without a context are callable from any thread.
 */
#ifndef ROAM_H_
#define ROAM_H_

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#  if defined(ROAM_BUILDING_LIBRARY)
#    define ROAM_API __declspec(dllexport)
#  else
#    define ROAM_API __declspec(dllimport)
#  endif
#else
#  define ROAM_API __attribute__((visibility("default")))
#endif

/* Zero-initialiser that is warning-free in both C99 and C++ (-Wextra). */
#ifdef __cplusplus
#  define ROAM_ZERO_INIT {}
#else
#  define ROAM_ZERO_INIT {0}
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- versions ------------------------------------------------------------------------ */
/* Packed as (major << 22) | (minor << 12) | patch, as Vulkan does. A library accepts a
 * header with the same major and a minor not newer than its own. */
#define ROAM_MAKE_VERSION(major, minor, patch) \
  ((((uint32_t)(major)) << 22) | (((uint32_t)(minor)) << 12) | ((uint32_t)(patch)))
#define ROAM_VERSION_MAJOR(v) ((uint32_t)(v) >> 22)
#define ROAM_VERSION_MINOR(v) (((uint32_t)(v) >> 12) & 0x3FFu)
#define ROAM_VERSION_PATCH(v) ((uint32_t)(v) & 0xFFFu)
#define ROAM_ABI_VERSION ROAM_MAKE_VERSION(0, 3, 0)

/* The library's own version (ROAM_ABI_VERSION of the header it was built from). Any thread. */
ROAM_API uint32_t roam_get_version(void);

/* ---- results ------------------------------------------------------------------------- */
typedef int32_t roam_result;
enum {
  ROAM_OK = 0,
  ROAM_NOT_READY = 1,                   /* asynchronous work still in progress */
  ROAM_TIMEOUT = 2,                     /* a wait ran out of time */
  ROAM_ERROR_INVALID_ARGUMENT = -1,     /* null pointer, NaN, out-of-range value */
  ROAM_ERROR_STRUCT_SIZE = -2,          /* struct_size does not match this library */
  ROAM_ERROR_VERSION_MISMATCH = -3,     /* header and library ABI versions differ */
  ROAM_ERROR_OUT_OF_MEMORY = -4,        /* the allocator returned NULL */
  ROAM_ERROR_INVALID_HANDLE = -5,       /* zero, foreign or destroyed handle */
  ROAM_ERROR_IO = -6,                   /* a file could not be opened or written */
  ROAM_ERROR_PARSE = -7,                /* a file is malformed or truncated */
  ROAM_ERROR_UNSUPPORTED = -8,          /* valid input this version cannot handle */
  ROAM_ERROR_BUFFER_TOO_SMALL = -9,     /* a caller buffer has too little capacity */
  ROAM_ERROR_CAPACITY = -10,            /* a fixed-size table is full */
  ROAM_ERROR_INTERNAL = -11,            /* a bug: please report it */
  ROAM_ERROR_QUEUE_FULL = -12,          /* the goal queue is full: try again after a pump */
  ROAM_ERROR_CANCELLED = -13            /* the request was cancelled */
};
/* A static English name for any result code ("ROAM_ERROR_PARSE: ..."). Any thread. */
ROAM_API const char* roam_result_string(roam_result result);

/* ---- allocator and logger (per context, never global) -------------------------------- */
typedef struct roam_allocator {
  /* Both set or both NULL (NULL: the C heap). alignment is a power of two <= 64. */
  void* (*alloc)(size_t size, size_t alignment, void* user_data);
  void (*free)(void* ptr, void* user_data);
  void* user_data;
} roam_allocator;

typedef enum roam_log_level {
  ROAM_LOG_ERROR = 0,
  ROAM_LOG_WARNING = 1,
  ROAM_LOG_INFO = 2
} roam_log_level;

/* What a log line is about, so hosts and tests can react without parsing text. */
typedef enum roam_log_item {
  ROAM_LOG_ITEM_GENERIC = 0,
  ROAM_LOG_ITEM_CONTEXT_CREATED = 1,
  ROAM_LOG_ITEM_CONTEXT_DESTROYED = 2,
  ROAM_LOG_ITEM_INVALID_ARGUMENT = 3,
  ROAM_LOG_ITEM_FILE_ERROR = 4,
  ROAM_LOG_ITEM_CLIP_LOADED = 5,
  ROAM_LOG_ITEM_STALE_HANDLE = 6
} roam_log_item;

typedef struct roam_logger {
  /* Called on the thread that made the call which logs; message is valid during the call. */
  void (*func)(roam_log_level level, roam_log_item item, const char* message, void* user_data);
  void* user_data;
} roam_logger;

/* ---- context ------------------------------------------------------------------------- */
typedef struct roam_context roam_context; /* opaque */

typedef struct roam_context_desc {
  uint32_t struct_size;  /* sizeof(roam_context_desc) */
  uint32_t abi_version;  /* ROAM_ABI_VERSION of the caller's header */
  roam_allocator allocator;
  roam_logger logger;
  uint32_t max_clips;    /* 0: default 64 */
  /* The model bundle (.roam, e.g. sdk/models/roam_default.roam), read once at creation: the
   * object descriptor field and the built-in goal reference pairs. NULL: no models; object
   * and goal functions then return ROAM_ERROR_UNSUPPORTED. */
  const char* bundle_path;
  uint32_t worker_threads;      /* goal-pose worker threads; 0: default 1, at most 64 */
  uint32_t max_pending_goals;   /* queued + running goal requests; 0: default 64 */
  uint32_t max_goal_tickets;    /* tickets not yet released (pending or finished); 0: 256 */
  uint32_t max_objects;         /* 0: default 64 */
  uint32_t max_characters;      /* animated characters alive at once; 0: default 64, at most 1024 */
} roam_context_desc;

static inline roam_context_desc roam_context_desc_default(void) {
  roam_context_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_context_desc);
  desc.abi_version = ROAM_ABI_VERSION;
  return desc;
}

/* Creates a context. Fails with ROAM_ERROR_STRUCT_SIZE / ROAM_ERROR_VERSION_MISMATCH when
 * the desc comes from another header, ROAM_ERROR_INVALID_ARGUMENT on NULL pointers. On
 * failure *out_context is NULL and the reason goes to the desc's logger (there is no
 * context yet to hold it; with a NULL desc only the result code tells). Any thread. */
ROAM_API roam_result roam_context_create(const roam_context_desc* desc, roam_context** out_context);
/* Destroys everything the context owns. NULL is ignored. The context's thread. */
ROAM_API void roam_context_destroy(roam_context* context);
/* The message of the last error on this context ("" if none); valid until the next call. */
ROAM_API const char* roam_context_last_error(const roam_context* context);

/* ---- canonical skeleton -------------------------------------------------------------- */
#define ROAM_MAX_JOINTS 64
#define ROAM_NAME_CAPACITY 32
#define ROAM_CANONICAL_JOINT_COUNT 27  /* joints of the canonical skeleton */

typedef struct roam_skeleton_info {
  uint32_t struct_size;
  uint32_t joint_count;
  int32_t parents[ROAM_MAX_JOINTS];              /* -1 for the root; parents[i] < i */
  char names[ROAM_MAX_JOINTS][ROAM_NAME_CAPACITY];
  float rest_offsets[ROAM_MAX_JOINTS][3];        /* metres, in the parent's frame */
} roam_skeleton_info;

static inline roam_skeleton_info roam_skeleton_info_default(void) {
  roam_skeleton_info info = ROAM_ZERO_INIT;
  info.struct_size = (uint32_t)sizeof(roam_skeleton_info);
  return info;
}

/* Fills the canonical skeleton every pose of this SDK uses (docs/skeleton.md). */
ROAM_API roam_result roam_get_skeleton(roam_context* context, roam_skeleton_info* out_info);

/* ---- poses --------------------------------------------------------------------------- */
/* A pose in caller-owned buffers. The caller sets the pointers and joint_capacity; the
 * library writes joint_count entries: local rotations as quaternions (x, y, z, w) and joint
 * positions in metres, in the frame root_translation is in (the world, for a character; the
 * clip's own frame, for a clip). Either array pointer may be NULL to skip it. */
typedef struct roam_pose {
  uint32_t struct_size;
  uint32_t joint_capacity;
  uint32_t joint_count;         /* out */
  float root_translation[3];    /* out: world position of the root joint (hips) */
  float* local_rotations;       /* joint_capacity * 4 floats */
  float* model_positions;       /* joint_capacity * 3 floats (the name is historical: see above) */
} roam_pose;

static inline roam_pose roam_pose_default(void) {
  roam_pose pose = ROAM_ZERO_INIT;
  pose.struct_size = (uint32_t)sizeof(roam_pose);
  return pose;
}

/* ---- motion clips (imported and retargeted onto the canonical skeleton) ---------------- */
typedef struct roam_clip { uint32_t id; } roam_clip;

typedef enum roam_motion_format {
  ROAM_MOTION_FORMAT_AUTO = 0,   /* from the file extension (.bvh, .amc) */
  ROAM_MOTION_FORMAT_BVH = 1,
  ROAM_MOTION_FORMAT_ASF_AMC = 2
} roam_motion_format;

typedef struct roam_clip_desc {
  uint32_t struct_size;
  roam_motion_format format;
  const char* path;              /* .bvh or .amc file, UTF-8 */
  const char* asf_path;          /* the skeleton of an .amc file; NULL otherwise */
  float target_fps;              /* 0: ROAM_RUNTIME_FPS */
} roam_clip_desc;

#define ROAM_RUNTIME_FPS 30.0f

static inline roam_clip_desc roam_clip_desc_default(void) {
  roam_clip_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_clip_desc);
  return desc;
}

typedef struct roam_clip_info {
  uint32_t struct_size;
  uint32_t frame_count;
  float fps;
  float duration_seconds;
  uint32_t source_joint_count;   /* joints in the file, End Sites included */
  uint32_t mapped_joint_count;   /* canonical joints driven by the joint map */
  float source_fps;
  float source_scale;            /* canonical leg length / source leg length */
} roam_clip_info;

static inline roam_clip_info roam_clip_info_default(void) {
  roam_clip_info info = ROAM_ZERO_INIT;
  info.struct_size = (uint32_t)sizeof(roam_clip_info);
  return info;
}

/* Imports a BVH (Bandai, CMU) or ASF/AMC (HDM05) clip, retargets it onto the canonical
 * skeleton (world bone directions kept, feet on the floor) and resamples it to target_fps.
 * The context's thread. */
ROAM_API roam_result roam_clip_load(roam_context* context, const roam_clip_desc* desc, roam_clip* out_clip);
ROAM_API roam_result roam_clip_get_info(roam_context* context, roam_clip clip, roam_clip_info* out_info);
/* Reads frame `frame` (0 <= frame < frame_count) into a caller pose. */
ROAM_API roam_result roam_clip_get_pose(roam_context* context, roam_clip clip, uint32_t frame, roam_pose* out_pose);

typedef enum roam_export_format {
  ROAM_EXPORT_FORMAT_AUTO = 0,   /* from the extension: .gltf, .glb, .bvh */
  ROAM_EXPORT_FORMAT_GLTF = 1,
  ROAM_EXPORT_FORMAT_BVH = 2
} roam_export_format;

typedef struct roam_export_desc {
  uint32_t struct_size;
  roam_export_format format;
  const char* path;              /* UTF-8; overwritten if it exists */
} roam_export_desc;

static inline roam_export_desc roam_export_desc_default(void) {
  roam_export_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_export_desc);
  return desc;
}

/* Writes the clip as glTF 2.0 (joint nodes with TRS animation channels plus one capsule
 * mesh per bone) or as BVH on the canonical skeleton. The context's thread. */
ROAM_API roam_result roam_clip_export(roam_context* context, roam_clip clip, const roam_export_desc* desc);
/* A clip from poses the host recorded (say a character's frames from roam_character_get_pose),
 * so it can be exported like any loaded clip. Canonical skeleton. */
typedef struct roam_clip_frames_desc {
  uint32_t struct_size;
  uint32_t frame_count;               /* >= 1 */
  float fps;                          /* > 0 */
  const float* root_translations;     /* frame_count * 3, metres */
  const float* local_rotations;       /* frame_count * ROAM_CANONICAL_JOINT_COUNT * 4 (x, y, z, w) */
} roam_clip_frames_desc;

static inline roam_clip_frames_desc roam_clip_frames_desc_default(void) {
  roam_clip_frames_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_clip_frames_desc);
  return desc;
}

/* ROAM_ERROR_INVALID_ARGUMENT for NULL arrays, no frames, a bad fps or non-finite values. The
 * context's thread. */
ROAM_API roam_result roam_clip_create(roam_context* context, const roam_clip_frames_desc* desc, roam_clip* out_clip);

/* Frees the clip; a stale or zero handle returns ROAM_ERROR_INVALID_HANDLE. */
ROAM_API roam_result roam_clip_destroy(roam_context* context, roam_clip clip);

/* ---- objects (furniture as the goal-pose service sees it) ------------------------------ */
typedef struct roam_object { uint32_t id; } roam_object;

#define ROAM_OBJECT_MIN_POINTS 64u
#define ROAM_OBJECT_MAX_POINTS 1000000u

/* An object from a point cloud (points != NULL) or from a mesh file (mesh_path != NULL),
 * exactly one of them. Coordinates: metres, Y up, floor at y = 0. The object is then placed
 * in the world: turned by `yaw` radians about +Y, then moved by `translation`; goal poses
 * come back in that world frame. */
typedef struct roam_object_desc {
  uint32_t struct_size;
  const float* points;       /* x, y, z per point; ROAM_OBJECT_MIN_POINTS..MAX_POINTS points */
  uint32_t point_count;
  uint32_t point_stride;     /* bytes from one point to the next; 0: 3 * sizeof(float) */
  const char* mesh_path;     /* .obj, .gltf or .glb, UTF-8; its surface is sampled */
  uint32_t sample_count;     /* points sampled from a mesh; 0: 2000 */
  uint32_t sample_seed;      /* 0: 1 */
  float yaw;                 /* radians about +Y */
  float translation[3];
} roam_object_desc;

static inline roam_object_desc roam_object_desc_default(void) {
  roam_object_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_object_desc);
  return desc;
}

/* Creates an object and encodes it with the bundle's descriptor field on the calling thread
 * (a few milliseconds). ROAM_ERROR_INVALID_ARGUMENT for an empty cloud, fewer than 64 or
 * more than 10^6 points, a NaN/Inf coordinate, both or neither of points/mesh_path, or a
 * bad stride; ROAM_ERROR_IO / ROAM_ERROR_PARSE for a mesh file; ROAM_ERROR_CAPACITY when
 * max_objects are alive; ROAM_ERROR_UNSUPPORTED without a bundle. The context's thread. */
ROAM_API roam_result roam_object_create(roam_context* context, const roam_object_desc* desc, roam_object* out_object);
/* Destroys an object. Goal requests already submitted on it still complete (they hold
 * their own reference). The context's thread. */
ROAM_API roam_result roam_object_destroy(roam_context* context, roam_object object);

/* ---- goal poses (asynchronous) ---------------------------------------------------------- */
typedef enum roam_action {
  ROAM_ACTION_SIT = 1,
  ROAM_ACTION_LIE = 2
} roam_action;

typedef enum roam_seat_category {
  ROAM_SEAT_ANY = 0,     /* every pair of the action is tried; the lowest energy wins */
  ROAM_SEAT_CHAIR = 1,   /* a seat with a backrest for one */
  ROAM_SEAT_SOFA = 2,
  ROAM_SEAT_STOOL = 3    /* no backrest: stools, benches */
} roam_seat_category;

typedef struct roam_goal_reference { uint32_t id; } roam_goal_reference;
typedef struct roam_goal_ticket { uint32_t id; } roam_goal_ticket;

#define ROAM_MAX_GOAL_STAGES 8

/* A host's own reference pair: a pose (canonical skeleton) on an object. Goals for the same
 * action and category then use it instead of the built-in pair (the newest one wins; with
 * ROAM_SEAT_ANY, the newest pair of each category is a candidate). */
typedef struct roam_goal_reference_desc {
  uint32_t struct_size;
  roam_action action;
  roam_seat_category category;
  roam_object object;             /* the reference object (its cloud is copied) */
  float root_translation[3];      /* world position of the hips on that object */
  const float* local_rotations;   /* ROAM_CANONICAL_JOINT_COUNT quaternions (x, y, z, w) */
  const char* name;               /* optional, for results and logs */
} roam_goal_reference_desc;

static inline roam_goal_reference_desc roam_goal_reference_desc_default(void) {
  roam_goal_reference_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_goal_reference_desc);
  return desc;
}

/* Registers a reference pair (prepared on the calling thread). The context's thread. */
ROAM_API roam_result roam_goal_reference_create(roam_context* context, const roam_goal_reference_desc* desc,
                                                roam_goal_reference* out_reference);

/* The outcome of one request, copied into caller memory. */
typedef struct roam_goal_result {
  uint32_t struct_size;
  roam_result status;                          /* ROAM_OK, ROAM_ERROR_CANCELLED, or the error */
  roam_action action;
  uint32_t joint_count;                        /* ROAM_CANONICAL_JOINT_COUNT */
  float root_translation[3];                   /* world, metres */
  float local_rotations[ROAM_MAX_JOINTS][4];   /* x, y, z, w; joint 0's is the world root rotation */
  float world_positions[ROAM_MAX_JOINTS][3];   /* metres */
  float world_rotations[ROAM_MAX_JOINTS][4];
  uint32_t stage_count;
  float stage_energy[ROAM_MAX_GOAL_STAGES];    /* energy at the end of each optimisation stage */
  float energy;                                /* final energy */
  uint32_t iterations;                         /* optimiser iterations over all starts and stages */
  float milliseconds;                          /* wall time of the solve on its worker */
  char reference_name[ROAM_NAME_CAPACITY];     /* which reference pair was used */
  char message[160];                           /* why it failed ("" on success) */
} roam_goal_result;

static inline roam_goal_result roam_goal_result_default(void) {
  roam_goal_result result = ROAM_ZERO_INIT;
  result.struct_size = (uint32_t)sizeof(roam_goal_result);
  return result;
}

/* Called from roam_pump() on the thread that pumps, once per ticket that ended (done,
 * failed or cancelled) and was not released before. `result` is valid during the call. */
typedef void (*roam_goal_callback)(roam_goal_ticket ticket, const roam_goal_result* result, void* user_data);

typedef struct roam_goal_desc {
  uint32_t struct_size;
  roam_object object;
  roam_action action;               /* 0: ROAM_ACTION_SIT */
  roam_seat_category category;      /* which pair(s) to transfer; see roam_seat_category */
  roam_goal_reference reference;    /* {0}: chosen by action and category */
  uint32_t seed;                    /* query sampling seed; 0: 1. Same seed, same pose */
  uint32_t yaw_starts;              /* starting orientations tried; 0: 8, at most 64 */
  uint32_t threads;                 /* threads screening the starts (the worker + threads-1 of
                                       its own); 0: 1. The pose does not depend on it */
  roam_goal_callback callback;      /* optional */
  void* user_data;
} roam_goal_desc;

static inline roam_goal_desc roam_goal_desc_default(void) {
  roam_goal_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_goal_desc);
  return desc;
}

/* Queues a goal-pose request; a worker thread solves it. ROAM_ERROR_QUEUE_FULL when
 * max_pending_goals are queued or running, ROAM_ERROR_CAPACITY when max_goal_tickets are
 * unreleased, ROAM_ERROR_INVALID_HANDLE for a bad object or reference. The context's thread. */
ROAM_API roam_result roam_goal_submit(roam_context* context, const roam_goal_desc* desc, roam_goal_ticket* out_ticket);
/* ROAM_NOT_READY while queued or running; otherwise the request's final status (ROAM_OK,
 * ROAM_ERROR_CANCELLED, ...), with the result copied into *out_result when it is not NULL.
 * The context's thread. */
ROAM_API roam_result roam_goal_poll(roam_context* context, roam_goal_ticket ticket, roam_goal_result* out_result);
/* As poll, but blocks up to timeout_ms for the request to end; ROAM_TIMEOUT if it did not.
 * Callbacks are not fired here (only roam_pump fires them). The context's thread. */
ROAM_API roam_result roam_goal_wait(roam_context* context, roam_goal_ticket ticket, uint32_t timeout_ms,
                                    roam_goal_result* out_result);
/* Asks the request to stop: a queued one ends at once, a running one within one optimiser
 * iteration (well under 50 ms). Idempotent: ROAM_OK for a ticket that already ended. The
 * context's thread. */
ROAM_API roam_result roam_goal_cancel(roam_context* context, roam_goal_ticket ticket);
/* Frees a ticket (cancelling it if it is still pending); its callback will not fire. The
 * handle is stale afterwards. The context's thread. */
ROAM_API roam_result roam_goal_release(roam_context* context, roam_goal_ticket ticket);
/* Fires the callbacks of requests that ended, on the calling thread, at most max_callbacks
 * of them (0: all); *out_fired (optional) receives the count. The context's thread. */
ROAM_API roam_result roam_pump(roam_context* context, uint32_t max_callbacks, uint32_t* out_fired);

/* Writes a finished goal pose and its object (when the object came from a mesh) as one glTF
 * or GLB, the format chosen as for roam_clip_export. The context's thread. */
ROAM_API roam_result roam_goal_export(roam_context* context, const roam_goal_result* result, roam_object object,
                                      const roam_export_desc* desc);


/* ---- characters (the animation runtime: l-NSM, blending, foot IK; docs/animation.md) ---- */
typedef struct roam_character { uint32_t id; } roam_character;

typedef enum roam_character_event_type {
  ROAM_EVENT_REACHED_APPROACH = 1,   /* arrived at the walking target in front of the goal */
  ROAM_EVENT_SEATED = 2,             /* the sitting goal pose is reached */
  ROAM_EVENT_LYING = 3,              /* the lying goal pose is reached */
  ROAM_EVENT_STOOD_UP = 4            /* standing again after roam_character_stand_up */
} roam_character_event_type;

/* Called from roam_step() on the stepping thread; `pose` is valid during the call only. */
typedef void (*roam_character_pose_callback)(roam_character character, const roam_pose* pose, void* user_data);
typedef void (*roam_character_event_callback)(roam_character character, roam_character_event_type type,
                                              uint64_t frame, void* user_data);

/* The host's own rig, onto which every pose of a character is retargeted (rest-pose-aligned
 * rotation transfer, root motion scaled by leg length; docs/animation.md §6). Copied at
 * roam_character_create. */
#define ROAM_MAX_HOST_JOINTS 256
typedef struct roam_host_skeleton {
  uint32_t joint_count;               /* 1 .. ROAM_MAX_HOST_JOINTS */
  const char* const* names;           /* joint_count UTF-8 names (used when canonical_joints is NULL) */
  const int32_t* parents;             /* -1 for joint 0 only; parents[i] < i */
  const float* rest_translations;     /* joint_count * 3, metres, in the parent's frame */
  const float* rest_rotations;        /* joint_count * 4 (x, y, z, w) local rest rotations; NULL: identity */
  const int32_t* canonical_joints;    /* optional: per joint the canonical joint index it is, or -1;
                                         NULL: matched by name (canonical, Bandai, CMU, HDM05 names) */
} roam_host_skeleton;

typedef struct roam_character_desc {
  uint32_t struct_size;
  float position[3];            /* start, on the floor (y ignored) */
  float yaw;                    /* start facing, radians about +Y (0: facing +Z) */
  const roam_host_skeleton* host_skeleton;  /* optional: poses come out on this rig */
  roam_character_pose_callback pose_callback;    /* optional: once per roam_step */
  roam_character_event_callback event_callback;  /* optional */
  void* user_data;
} roam_character_desc;

static inline roam_character_desc roam_character_desc_default(void) {
  roam_character_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_character_desc);
  return desc;
}

/* Low-level control: the host steers. Replaces any high-level interaction in progress. */
typedef struct roam_character_control {
  uint32_t struct_size;
  float move_direction[3];      /* world xz (y ignored); normalised inside; zero: stand */
  float speed;                  /* m/s, 0 .. 3 */
  float facing[3];              /* world xz; zero: keep the current facing */
  roam_action action;           /* 0: walk/idle by speed; SIT / LIE use the goal set by
                                   roam_character_set_goal */
} roam_character_control;

static inline roam_character_control roam_character_control_default(void) {
  roam_character_control control = ROAM_ZERO_INIT;
  control.struct_size = (uint32_t)sizeof(roam_character_control);
  return control;
}

/* A host occupancy grid on the floor for walking around furniture: cell (i, k) covers
 * x in [origin_x + i*cell_size, +cell_size), z likewise; nonzero = blocked. */
typedef struct roam_occupancy_map {
  float origin_x, origin_z;
  float cell_size;              /* metres, > 0 */
  uint32_t width, depth;        /* cells along x and z, each 1 .. 1024 */
  const uint8_t* cells;         /* width * depth, row k = z index */
} roam_occupancy_map;

/* High level: walk to the goal's approach point, turn, sit or lie on it. */
typedef struct roam_interact_desc {
  uint32_t struct_size;
  const roam_goal_result* goal;      /* a finished goal (status ROAM_OK) */
  roam_object object;                /* optional: decides the side to approach a lying goal from */
  const roam_occupancy_map* map;     /* optional: the walk avoids blocked cells (grid A*) */
} roam_interact_desc;

static inline roam_interact_desc roam_interact_desc_default(void) {
  roam_interact_desc desc = ROAM_ZERO_INIT;
  desc.struct_size = (uint32_t)sizeof(roam_interact_desc);
  return desc;
}

/* What a character is doing now. */
typedef enum roam_character_mode {
  ROAM_CHARACTER_CONTROLLED = 0,     /* low level, or idle */
  ROAM_CHARACTER_APPROACHING = 1,
  ROAM_CHARACTER_TURNING = 2,
  ROAM_CHARACTER_SETTLING = 3,       /* sitting / lying down */
  ROAM_CHARACTER_HOLDING = 4,        /* seated or lying */
  ROAM_CHARACTER_STANDING_UP = 5
} roam_character_mode;

typedef struct roam_character_state {
  uint32_t struct_size;
  roam_character_mode mode;
  uint64_t frame;                    /* network frames stepped */
  float root_position[3];            /* on the floor under the hips */
  float root_yaw;
  float hips[3];
  float foot_contacts[2];            /* left, right: the network's contact probability */
  float blend_weight;                /* bidirectional blending weight w (0 without a goal) */
  float goal_distance;               /* mean joint distance to the goal pose (m) */
  float action_values[4];            /* idle, walk, sit, lie */
} roam_character_state;

static inline roam_character_state roam_character_state_default(void) {
  roam_character_state state = ROAM_ZERO_INIT;
  state.struct_size = (uint32_t)sizeof(roam_character_state);
  return state;
}

/* Creates a character standing at desc->position. ROAM_ERROR_UNSUPPORTED when the bundle has
 * no motion network, ROAM_ERROR_CAPACITY when max_characters are alive, ROAM_ERROR_INVALID_ARGUMENT
 * for a bad host skeleton (with the reason). The context's thread. */
ROAM_API roam_result roam_character_create(roam_context* context, const roam_character_desc* desc,
                                           roam_character* out_character);
/* Destroys a character; a stale handle returns ROAM_ERROR_INVALID_HANDLE. The context's thread. */
ROAM_API roam_result roam_character_destroy(roam_context* context, roam_character character);
/* Low-level control, taking effect at the next network frame; ends any interaction. The
 * context's thread. */
ROAM_API roam_result roam_character_set_control(roam_context* context, roam_character character,
                                                const roam_character_control* control);
/* The goal pose a SIT / LIE control blends toward; NULL clears it. The context's thread. */
ROAM_API roam_result roam_character_set_goal(roam_context* context, roam_character character,
                                             const roam_goal_result* goal);
/* High level: walk to the goal, turn, sit or lie (docs/animation.md §5). ROAM_ERROR_INVALID_ARGUMENT
 * for an unfinished goal or a map with no free path. The context's thread. */
ROAM_API roam_result roam_character_interact(roam_context* context, roam_character character,
                                             const roam_interact_desc* desc);
/* Leaves a seat (only while settling or holding; ROAM_ERROR_INVALID_ARGUMENT otherwise). The
 * context's thread. */
ROAM_API roam_result roam_character_stand_up(roam_context* context, roam_character character);
/* What the character is doing (mode, root, contacts, blend weight). The context's thread. */
ROAM_API roam_result roam_character_get_state(roam_context* context, roam_character character,
                                              roam_character_state* out_state);

/* Advances every character by dt seconds (0 < dt <= 1): the network runs at
 * ROAM_RUNTIME_FPS, as many frames as the accumulated time holds (at most 8 per call, the
 * rest is dropped), and poses in between are interpolated. Pose callbacks fire once per
 * character per call, event callbacks as events happen. No heap allocation after the first
 * call. The context's thread. */
ROAM_API roam_result roam_step(roam_context* context, float dt);
/* The character's pose at the time of the last roam_step (interpolated): on the canonical
 * skeleton, or on the host skeleton when the character has one (joint_count = its joints;
 * ROAM_ERROR_BUFFER_TOO_SMALL when joint_capacity is below that). Pose callbacks get the same.
 * The context's thread. */
ROAM_API roam_result roam_character_get_pose(roam_context* context, roam_character character, roam_pose* out_pose);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ROAM_H_ */
