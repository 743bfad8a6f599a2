// The C# binding end to end under Mono (ctest csharp.console, bindings/csharp/CMakeLists.txt).
//  1. Layout: every struct, constant and function of roam.h, as printed by struct_sizes (a C
//     program generated from the header, run here), against the C# declarations. It checks sizes, field
//     offsets and widths, blittability, Default() struct_size, enum values and entry points.
//  2. The raw layer: a logger with GCHandle user data, struct_size and version checks, stale handles.
//  3. The safe layer: a point cloud sampled here from the bundled chair OBJ becomes an object, a
//     sitting goal is solved and waited for, and a character 2.5 m away walks up and sits. Poses
//     and state are read back, a clip is recorded and exported, and bad input fails with its code.
// Prints "RoamTest: all N checks passed" only when nothing failed; exits 1 with FAIL lines otherwise.
//
// Usage: mono RoamTest.exe <struct_sizes program> <roam_default.roam> <chair.obj> <output dir>
using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Reflection;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;
using System.Threading;
using Roam;
using static Roam.Native;

internal static unsafe class RoamTest {
  private static int checks_, failures_;

  private static void Check(bool ok, string what) {
    ++checks_;
    if (!ok) {
      ++failures_;
      Console.WriteLine("FAIL: " + what);
    }
  }
  // A check that later steps depend on: stop here.
  private static void Require(bool ok, string what) {
    Check(ok, what);
    if (!ok) throw new InvalidOperationException("required: " + what);
  }
  // The call must throw RoamException with this code and a non-empty roam_context_last_error.
  private static RoamException Expect(roam_result code, string what, Action call) {
    try {
      call();
      Check(false, what + ": no exception, expected " + code);
      return null;
    } catch (RoamException e) {
      Check(e.Result == code, what + ": got " + e.Result + ", expected " + code + " (" + e.Message + ")");
      Check(e.ResultName.StartsWith(code.ToString(), StringComparison.Ordinal), what + ": result name '" + e.ResultName + "'");
      Check(e.LastError.Length > 0, what + ": an empty last error");
      return e;
    }
  }
  private static bool Finite(float v) { return !float.IsNaN(v) && !float.IsInfinity(v); }
  private static bool AllFinite(float[] a, int count) {
    for (int i = 0; i < count; ++i) {
      if (!Finite(a[i])) return false;
    }
    return true;
  }

  public static int Main(string[] args) {
    if (args.Length != 4) {
      Console.WriteLine("usage: RoamTest.exe <struct_sizes program> <roam_default.roam> <chair.obj> <output dir>");
      return 2;
    }
    Stopwatch total = Stopwatch.StartNew();
    string summary = "";
    try {
      Layout(args[0]);
      RawLayer();
      summary = SafeLayer(args[1], args[2], args[3]);
      ForgottenContext();
    } catch (DllNotFoundException e) {
      Check(false, "libroam not found (" + e.Message + "): run with LD_LIBRARY_PATH set to the directory of libroam.so");
    } catch (Exception e) {
      Check(false, "unexpected exception: " + e);
    }
    if (failures_ > 0) {
      Console.WriteLine("RoamTest: FAILED, " + failures_ + " of " + checks_ + " checks");
      return 1;
    }
    Console.WriteLine(string.Format(CultureInfo.InvariantCulture, "RoamTest: all {0} checks passed in {1:F1} s ({2})", checks_,
                                    total.Elapsed.TotalSeconds, summary));
    return 0;
  }

  // ---- 1. layout ------------------------------------------------------------------------------
  private static int FieldSize(FieldInfo f) {
    FixedBufferAttribute fixedBuffer = (FixedBufferAttribute)Attribute.GetCustomAttribute(f, typeof(FixedBufferAttribute));
    if (fixedBuffer != null) return Marshal.SizeOf(fixedBuffer.ElementType) * fixedBuffer.Length;
    if (f.FieldType.IsPointer) return IntPtr.Size;
    if (f.FieldType.IsEnum) return Marshal.SizeOf(Enum.GetUnderlyingType(f.FieldType));
    return Marshal.SizeOf(f.FieldType);
  }

  private static string[] RunStructSizes(string program) {
    var start = new ProcessStartInfo(program) { UseShellExecute = false, RedirectStandardOutput = true };
    using (Process p = Process.Start(start)) {
      string text = p.StandardOutput.ReadToEnd();
      p.WaitForExit();
      Require(p.ExitCode == 0, program + " exited with " + p.ExitCode);
      return text.Split(new[] { '\n' }, StringSplitOptions.RemoveEmptyEntries);
    }
  }

  private static void Layout(string path) {
    const BindingFlags Fields = BindingFlags.Instance | BindingFlags.Public | BindingFlags.NonPublic;
    var structs = new HashSet<string>();
    var constants = new HashSet<string>();
    var functions = new HashSet<string>();
    int fieldsChecked = 0;
    foreach (string line in RunStructSizes(path)) {
      string[] t = line.Split(new[] { ' ' }, StringSplitOptions.RemoveEmptyEntries);
      if (t.Length == 0) continue;
      if (t[0] == "struct") {
        string name = t[1];
        int size = int.Parse(t[2], CultureInfo.InvariantCulture);
        structs.Add(name);
        Type type = typeof(Native).GetNestedType(name);
        if (type == null) {
          Check(false, "struct " + name + " of roam.h has no C# struct Native." + name);
          continue;
        }
        Check(type.IsValueType && !type.IsEnum && type.IsLayoutSequential, name + " is a sequential struct");
        Check(Marshal.SizeOf(type) == size, name + ": Marshal.SizeOf " + Marshal.SizeOf(type) + ", C sizeof " + size);
        try {  // pinning succeeds only for blittable types
          GCHandle.Alloc(Activator.CreateInstance(type), GCHandleType.Pinned).Free();
          Check(true, name + " is blittable");
        } catch (ArgumentException) {
          Check(false, name + " is not blittable");
        }
        Check(type.GetFields(Fields).Length == t.Length - 3,
              name + ": " + type.GetFields(Fields).Length + " C# fields, " + (t.Length - 3) + " in C");
        for (int i = 3; i < t.Length; ++i) {
          string[] f = t[i].Split(':');
          FieldInfo field = type.GetField(f[0], Fields);
          if (field == null) {
            Check(false, name + "." + f[0] + " is missing in C#");
            continue;
          }
          int offset = (int)Marshal.OffsetOf(type, f[0]);
          Check(offset == int.Parse(f[1], CultureInfo.InvariantCulture), name + "." + f[0] + ": offset " + offset + ", C " + f[1]);
          Check(FieldSize(field) == int.Parse(f[2], CultureInfo.InvariantCulture),
                name + "." + f[0] + ": " + FieldSize(field) + " bytes, C " + f[2]);
          ++fieldsChecked;
        }
        // Default() reproduces the header's roam_*_default(): struct_size from this build.
        if (type.GetField("struct_size", Fields) != null) {
          MethodInfo make = type.GetMethod("Default", BindingFlags.Public | BindingFlags.Static);
          Check(make != null, name + ".Default() exists");
          if (make != null) {
            object made = make.Invoke(null, null);
            Check((uint)type.GetField("struct_size").GetValue(made) == (uint)size, name + ".Default().struct_size is sizeof");
          }
        }
      } else if (t[0] == "const") {
        constants.Add(t[1]);
        double expected = double.Parse(t[2], CultureInfo.InvariantCulture);
        object value = ConstantValue(t[1]);
        Check(value != null, "constant " + t[1] + " of roam.h is missing in C#");
        if (value != null) Check(Convert.ToDouble(value) == expected, t[1] + " = " + value + ", C " + t[2]);
      } else if (t[0] == "function") {
        functions.Add(t[1]);
        MethodInfo m = typeof(Native).GetMethod(t[1], BindingFlags.Public | BindingFlags.Static);
        if (m == null || (m.Attributes & MethodAttributes.PinvokeImpl) == 0) {
          Check(false, "function " + t[1] + " of roam.h has no DllImport");
          continue;
        }
        Check(m.GetParameters().Length == int.Parse(t[2], CultureInfo.InvariantCulture), t[1] + ": parameter count");
        var import = (DllImportAttribute)Attribute.GetCustomAttribute(m, typeof(DllImportAttribute));
        if (import != null) Check(import.CallingConvention == CallingConvention.Cdecl, t[1] + " is Cdecl");
        try {
          Marshal.Prelink(m);  // resolves the entry point in libroam without calling it
          Check(true, t[1] + " resolves");
        } catch (EntryPointNotFoundException) {
          Check(false, t[1] + " is not exported by libroam");
        }
      }
    }
    Require(structs.Count >= 20 && constants.Count >= 40 && functions.Count >= 30,
            path + " lists " + structs.Count + " structs, " + constants.Count + " constants, " + functions.Count + " functions");
    // And the other way: nothing in C# that the header does not have.
    foreach (Type nested in typeof(Native).GetNestedTypes()) {
      if (nested.IsEnum) {
        foreach (string member in Enum.GetNames(nested)) Check(constants.Contains(member), nested.Name + "." + member + " is not in roam.h");
      } else if (nested.IsValueType) {
        Check(structs.Contains(nested.Name), "struct " + nested.Name + " is not in roam.h");
      }
    }
    foreach (FieldInfo f in typeof(Native).GetFields(BindingFlags.Public | BindingFlags.Static)) {
      if (f.IsLiteral && f.Name.StartsWith("ROAM_", StringComparison.Ordinal)) Check(constants.Contains(f.Name), f.Name + " is not in roam.h");
    }
    foreach (MethodInfo m in typeof(Native).GetMethods(BindingFlags.Public | BindingFlags.Static)) {
      if ((m.Attributes & MethodAttributes.PinvokeImpl) != 0) Check(functions.Contains(m.Name), m.Name + " is not in roam.h");
    }
    Console.WriteLine("layout: " + structs.Count + " structs (" + fieldsChecked + " fields), " + constants.Count + " constants, " +
                      functions.Count + " functions checked against roam.h");
  }

  private static object ConstantValue(string name) {
    FieldInfo f = typeof(Native).GetField(name, BindingFlags.Public | BindingFlags.Static);
    if (f != null && f.IsLiteral) return f.GetRawConstantValue();
    foreach (Type nested in typeof(Native).GetNestedTypes()) {
      if (!nested.IsEnum) continue;
      FieldInfo member = nested.GetField(name, BindingFlags.Public | BindingFlags.Static);
      if (member != null) return member.GetRawConstantValue();
    }
    return null;
  }

  // ---- 2. the raw layer ---------------------------------------------------------------------------
  private sealed class LogSink {
    public readonly List<roam_log_item> Items = new List<roam_log_item>();
    public readonly List<string> Messages = new List<string>();
    public int WrongThread;
    public int Thread = System.Threading.Thread.CurrentThread.ManagedThreadId;
  }

  // A static delegate in a static field: alive for the whole run, as the library may call it any time.
  private static readonly roam_log_func RawLogger = RawLog;

  [AOT.MonoPInvokeCallback(typeof(roam_log_func))]
  private static void RawLog(roam_log_level level, roam_log_item item, IntPtr message, IntPtr user) {
    var sink = (LogSink)GCHandle.FromIntPtr(user).Target;
    sink.Items.Add(item);
    sink.Messages.Add(Utf8ToString((byte*)message));
    if (Thread.CurrentThread.ManagedThreadId != sink.Thread) ++sink.WrongThread;
  }

  private static void RawLayer() {
    uint version = roam_get_version();
    Check(ROAM_VERSION_MAJOR(version) == ROAM_VERSION_MAJOR(ROAM_ABI_VERSION) && ROAM_VERSION_MINOR(version) >= ROAM_VERSION_MINOR(ROAM_ABI_VERSION),
          "library version " + version + " serves header " + ROAM_ABI_VERSION);
    Check(ROAM_MAKE_VERSION(0, 3, 0) == ROAM_ABI_VERSION, "ROAM_MAKE_VERSION packs as the header");
    foreach (roam_result r in Enum.GetValues(typeof(roam_result))) {
      Check(ResultString(r).StartsWith(r.ToString(), StringComparison.Ordinal), "roam_result_string(" + r + ") = " + ResultString(r));
    }

    var sink = new LogSink();
    GCHandle user = GCHandle.Alloc(sink);
    try {
      roam_context_desc desc = roam_context_desc.Default();
      desc.logger.func = Marshal.GetFunctionPointerForDelegate(RawLogger);
      desc.logger.user_data = GCHandle.ToIntPtr(user);
      IntPtr ctx;

      roam_context_desc wrong = desc;
      wrong.struct_size = 4;
      Check(roam_context_create(&wrong, out ctx) == roam_result.ROAM_ERROR_STRUCT_SIZE && ctx == IntPtr.Zero, "struct_size 4 is refused");
      Check(sink.Messages.Count == 1 && sink.Messages[0].Contains("struct_size"), "the logger says why the desc was refused");
      wrong = desc;
      wrong.abi_version = ROAM_MAKE_VERSION(ROAM_VERSION_MAJOR(ROAM_ABI_VERSION) + 1, 0, 0);
      Check(roam_context_create(&wrong, out ctx) == roam_result.ROAM_ERROR_VERSION_MISMATCH, "another major version is refused");
      wrong.abi_version = ROAM_MAKE_VERSION(ROAM_VERSION_MAJOR(version), ROAM_VERSION_MINOR(version) + 1, 0);
      Check(roam_context_create(&wrong, out ctx) == roam_result.ROAM_ERROR_VERSION_MISMATCH, "a newer minor version is refused");
      wrong = desc;
      wrong.allocator.alloc = (IntPtr)1;  // alloc without free
      Check(roam_context_create(&wrong, out ctx) == roam_result.ROAM_ERROR_INVALID_ARGUMENT, "an allocator with alloc only is refused");
      Check(roam_context_create(null, out ctx) == roam_result.ROAM_ERROR_INVALID_ARGUMENT, "a NULL desc is refused");

      sink.Items.Clear();
      Require(roam_context_create(&desc, out ctx) == roam_result.ROAM_OK && ctx != IntPtr.Zero, "a context without a bundle");
      Check(sink.Items.Contains(roam_log_item.ROAM_LOG_ITEM_CONTEXT_CREATED), "the logger heard CONTEXT_CREATED through its GCHandle");

      roam_skeleton_info info = roam_skeleton_info.Default();
      Require(roam_get_skeleton(ctx, &info) == roam_result.ROAM_OK, "roam_get_skeleton");
      Check(info.joint_count == ROAM_CANONICAL_JOINT_COUNT, "the canonical skeleton has 27 joints");
      bool tree = info.parents[0] == -1;
      for (int j = 1; j < info.joint_count; ++j) tree = tree && info.parents[j] >= 0 && info.parents[j] < j;
      Check(tree, "parents[0] = -1 and parents[j] < j");
      Check(info.GetName(0).Length > 0 && info.GetName(0) != info.GetName(1), "joint names read from the char[64][32] buffer: " + info.GetName(0));
      info.struct_size = 0;
      Check(roam_get_skeleton(ctx, &info) == roam_result.ROAM_ERROR_STRUCT_SIZE, "an uninitialised out struct is refused");

      sink.Items.Clear();
      Check(roam_clip_destroy(ctx, new roam_clip()) == roam_result.ROAM_ERROR_INVALID_HANDLE, "the zero clip handle is refused");
      Check(LastError(ctx).Contains("handle"), "last error names the handle: " + LastError(ctx));
      Check(sink.Items.Contains(roam_log_item.ROAM_LOG_ITEM_STALE_HANDLE), "the logger heard STALE_HANDLE");
      roam_object_desc object_desc = roam_object_desc.Default();
      roam_object obj;
      Check(roam_object_create(ctx, &object_desc, out obj) == roam_result.ROAM_ERROR_UNSUPPORTED, "objects need a bundle");

      sink.Items.Clear();
      roam_context_destroy(ctx);
      Check(sink.Items.Contains(roam_log_item.ROAM_LOG_ITEM_CONTEXT_DESTROYED), "the logger heard CONTEXT_DESTROYED");
      Check(sink.WrongThread == 0, "the logger ran on the calling thread");
      roam_context_destroy(IntPtr.Zero);  // NULL is ignored
    } finally {
      user.Free();
    }
  }

  // ---- 3. the safe layer --------------------------------------------------------------------------
  // Area-weighted surface samples of an OBJ (v and f lines; polygons as fans; 1-based or negative
  // indices), with a fixed-seed xorshift so every runtime draws the same cloud.
  private static float[] SampleObj(string path, int count, uint seed, out float[] lo, out float[] hi) {
    var v = new List<float>();
    var tris = new List<int>();
    foreach (string raw in File.ReadLines(path)) {
      string line = raw.Trim();
      if (line.StartsWith("v ", StringComparison.Ordinal)) {
        string[] t = line.Split(new[] { ' ', '\t' }, StringSplitOptions.RemoveEmptyEntries);
        for (int i = 1; i <= 3; ++i) v.Add(float.Parse(t[i], CultureInfo.InvariantCulture));
      } else if (line.StartsWith("f ", StringComparison.Ordinal)) {
        string[] t = line.Split(new[] { ' ', '\t' }, StringSplitOptions.RemoveEmptyEntries);
        var face = new List<int>();
        for (int i = 1; i < t.Length; ++i) {
          int index = int.Parse(t[i].Split('/')[0], CultureInfo.InvariantCulture);
          face.Add(index > 0 ? index - 1 : v.Count / 3 + index);
        }
        for (int i = 1; i + 1 < face.Count; ++i) tris.AddRange(new[] { face[0], face[i], face[i + 1] });
      }
    }
    lo = new[] { float.MaxValue, float.MaxValue, float.MaxValue };
    hi = new[] { float.MinValue, float.MinValue, float.MinValue };
    for (int i = 0; i < v.Count; ++i) {
      lo[i % 3] = Math.Min(lo[i % 3], v[i]);
      hi[i % 3] = Math.Max(hi[i % 3], v[i]);
    }
    int n = tris.Count / 3;
    var cumulative = new double[n];
    double area = 0.0;
    for (int k = 0; k < n; ++k) {
      int a = 3 * tris[3 * k], b = 3 * tris[3 * k + 1], c = 3 * tris[3 * k + 2];
      double ux = v[b] - v[a], uy = v[b + 1] - v[a + 1], uz = v[b + 2] - v[a + 2];
      double wx = v[c] - v[a], wy = v[c + 1] - v[a + 1], wz = v[c + 2] - v[a + 2];
      double cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
      area += 0.5 * Math.Sqrt(cx * cx + cy * cy + cz * cz);
      cumulative[k] = area;
    }
    uint state = seed == 0 ? 1u : seed;
    Func<double> next = () => {
      state ^= state << 13;
      state ^= state >> 17;
      state ^= state << 5;
      return state / 4294967296.0;
    };
    var points = new float[count * 3];
    for (int s = 0; s < count; ++s) {
      int k = Array.BinarySearch(cumulative, next() * area);
      if (k < 0) k = ~k;
      k = Math.Min(k, n - 1);
      double r1 = Math.Sqrt(next()), r2 = next();
      double wa = 1.0 - r1, wb = r1 * (1.0 - r2), wc = r1 * r2;
      int a = 3 * tris[3 * k], b = 3 * tris[3 * k + 1], c = 3 * tris[3 * k + 2];
      for (int i = 0; i < 3; ++i) points[3 * s + i] = (float)(wa * v[a + i] + wb * v[b + i] + wc * v[c + i]);
    }
    return points;
  }

  private static float Distance(float[] p, float x, float y, float z) {
    float dx = p[0] - x, dy = p[1] - y, dz = p[2] - z;
    return (float)Math.Sqrt(dx * dx + dy * dy + dz * dz);
  }

  private static string SafeLayer(string bundle, string chairObj, string outDir) {
    int mainThread = Thread.CurrentThread.ManagedThreadId;
    var logged = new List<roam_log_item>();
    bool throwFromLogger = false;
    RoamLogHandler logger = (level, item, message) => {
      logged.Add(item);
      if (throwFromLogger) {
        throwFromLogger = false;
        throw new InvalidOperationException("thrown by the logger");
      }
    };

    // A bundle that is not there: the reason comes through the logger into the exception.
    RoamException missing = null;
    try {
      new RoamContext(Path.Combine(outDir, "no_such_bundle.roam"), logger).Dispose();
    } catch (RoamException e) {
      missing = e;
    }
    Check(missing != null && (int)missing.Result < 0 && missing.LastError.Length > 0,
          "a missing bundle throws with the logged reason: " + (missing != null ? missing.Message : "nothing thrown"));

    var options = roam_context_desc.Default();
    options.max_characters = 4;
    using (var ctx = new RoamContext(bundle, logger, options)) {
      Check(logged.Contains(roam_log_item.ROAM_LOG_ITEM_CONTEXT_CREATED), "the safe logger heard CONTEXT_CREATED");

      // The chair as a point cloud sampled here (the C# host's own geometry, as Unity would pass it).
      float[] lo, hi;
      float[] cloud = SampleObj(chairObj, 2000, 7, out lo, out hi);
      Check(Math.Abs(lo[1]) < 0.01f && hi[1] > 0.9f && hi[1] < 1.05f, "the chair OBJ stands on the floor, about 0.98 m tall");
      Check(AllFinite(cloud, cloud.Length), "sampled points are finite");

      float[] bad = (float[])cloud.Clone();
      bad[3 * 100 + 1] = float.NaN;
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "a NaN point", () => ctx.CreateObject(bad));
      var few = new float[3 * (ROAM_OBJECT_MIN_POINTS - 1)];
      Array.Copy(cloud, few, few.Length);
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "63 points", () => ctx.CreateObject(few));
      Expect(roam_result.ROAM_ERROR_IO, "a mesh that does not exist", () => ctx.CreateObjectFromMesh(Path.Combine(outDir, "none.obj")));

      roam_object chair = ctx.CreateObject(cloud);
      Check(chair.id != 0, "the chair object has a handle");

      // A sitting goal, with a callback that fires in Pump on this thread.
      int callbacks = 0, callbackThread = -1;
      roam_result callbackStatus = roam_result.ROAM_ERROR_INTERNAL;
      roam_goal_desc goalDesc = roam_goal_desc.Default();
      goalDesc.@object = chair;
      goalDesc.action = roam_action.ROAM_ACTION_SIT;
      goalDesc.seed = 3;
      Stopwatch solve = Stopwatch.StartNew();
      roam_goal_ticket ticket = ctx.SubmitGoal(goalDesc, (roam_goal_ticket t, ref roam_goal_result r) => {
        ++callbacks;
        callbackThread = Thread.CurrentThread.ManagedThreadId;
        callbackStatus = r.status;
      });
      roam_goal_result goal = roam_goal_result.Default();
      roam_result polled = ctx.PollGoal(ticket, ref goal);
      Check(polled == roam_result.ROAM_NOT_READY || polled == roam_result.ROAM_OK, "poll right after submit: " + polled);
      Check(callbacks == 0, "no callback outside Pump");
      roam_result waited = ctx.WaitGoal(ticket, 180000, ref goal);
      double solveMs = solve.Elapsed.TotalMilliseconds;
      Require(waited == roam_result.ROAM_OK, "the goal is solved: " + waited + " " + goal.GetMessage());
      Check(callbacks == 0, "no callback inside Wait");
      Check(ctx.Pump() == 1 && callbacks == 1, "Pump fires the goal callback once");
      Check(callbackThread == mainThread && callbackStatus == roam_result.ROAM_OK, "the callback ran on the pumping thread with ROAM_OK");
      Check(ctx.Pump() == 0 && callbacks == 1, "a second Pump fires nothing");

      Check(goal.status == roam_result.ROAM_OK && goal.joint_count == ROAM_CANONICAL_JOINT_COUNT, "the goal result has 27 joints");
      bool finite = true;
      for (int j = 0; j < goal.joint_count; ++j) {
        for (int i = 0; i < 3; ++i) finite = finite && Finite(goal.world_positions[3 * j + i]);
        for (int i = 0; i < 4; ++i) finite = finite && Finite(goal.local_rotations[4 * j + i]);
      }
      Check(finite, "the goal pose is finite");
      float[] seat = { goal.world_positions[0], goal.world_positions[1], goal.world_positions[2] };
      Check(Math.Abs(seat[0]) < 0.35f && Math.Abs(seat[2]) < 0.45f && seat[1] > 0.25f && seat[1] < 0.9f,
            string.Format(CultureInfo.InvariantCulture, "the goal hips ({0:F2}, {1:F2}, {2:F2}) are on the chair", seat[0], seat[1], seat[2]));
      Check(goal.GetMessage() == "", "no failure message");

      // A character 2.5 m in front of the chair (which faces +Z), facing it, walks up and sits.
      var events = new List<roam_character_event_type>();
      ulong seatedFrame = 0;
      int poseCallbacks = 0;
      bool poseCallbackFinite = true;
      roam_character_desc characterDesc = roam_character_desc.Default();
      characterDesc.position[0] = 0.3f;
      characterDesc.position[2] = 2.5f;
      characterDesc.yaw = (float)Math.PI;  // 0 faces +Z
      roam_character character = ctx.CreateCharacter(characterDesc, (c, type, frame) => {
        events.Add(type);
        if (type == roam_character_event_type.ROAM_EVENT_SEATED) seatedFrame = frame;
      }, (c, pose) => {
        ++poseCallbacks;
        poseCallbackFinite = poseCallbackFinite && pose.JointCount == ROAM_CANONICAL_JOINT_COUNT && AllFinite(pose.ModelPositions, pose.JointCount * 3);
      });
      ctx.Interact(character, ref goal, chair);

      var current = new RoamPose();
      ctx.GetPose(character, current);  // before any step: the standing start
      float startDistance = Distance(current.RootTranslation, seat[0], seat[1], seat[2]);
      const float dt = 1.0f / ROAM_RUNTIME_FPS;
      const int maxFrames = 450;
      var rootTrack = new List<float>();
      var rotationTrack = new List<float>();
      bool posesFinite = true, sawApproach = false;
      roam_character_state state = roam_character_state.Default();
      int steps = 0;
      for (; steps < maxFrames; ++steps) {
        ctx.Step(dt);
        if (steps % 60 == 0) GC.Collect();  // trampolines and pinned buffers must survive collections
        ctx.GetPose(character, current);
        posesFinite = posesFinite && current.JointCount == ROAM_CANONICAL_JOINT_COUNT && AllFinite(current.RootTranslation, 3) &&
                      AllFinite(current.ModelPositions, current.JointCount * 3) && AllFinite(current.LocalRotations, current.JointCount * 4);
        rootTrack.AddRange(current.RootTranslation);
        for (int i = 0; i < ROAM_CANONICAL_JOINT_COUNT * 4; ++i) rotationTrack.Add(current.LocalRotations[i]);
        state = ctx.GetState(character);
        sawApproach = sawApproach || state.mode == roam_character_mode.ROAM_CHARACTER_APPROACHING;
        if (events.Contains(roam_character_event_type.ROAM_EVENT_SEATED) && state.mode == roam_character_mode.ROAM_CHARACTER_HOLDING) {
          ++steps;
          break;
        }
      }
      float endDistance = Distance(current.RootTranslation, seat[0], seat[1], seat[2]);
      Check(posesFinite, "every pose read back is finite");
      Check(sawApproach, "the character was APPROACHING on the way");
      Check(events.Contains(roam_character_event_type.ROAM_EVENT_REACHED_APPROACH), "event REACHED_APPROACH");
      Check(events.Contains(roam_character_event_type.ROAM_EVENT_SEATED), "event SEATED within " + maxFrames + " frames");
      Check(state.mode == roam_character_mode.ROAM_CHARACTER_HOLDING, "mode HOLDING at the end: " + state.mode);
      Check(state.frame >= seatedFrame && seatedFrame > 0, "the state's frame count passed the seated frame");
      Check(startDistance > 2.0f && endDistance < 0.10f,
            string.Format(CultureInfo.InvariantCulture, "the hips moved to the seat: {0:F2} m -> {1:F3} m", startDistance, endDistance));
      Check(Distance(new[] { state.hips[0], state.hips[1], state.hips[2] }, seat[0], seat[1], seat[2]) < 0.10f, "state.hips is on the seat too");
      Check(poseCallbacks == steps && poseCallbackFinite, "one finite pose callback per Step (" + poseCallbacks + " for " + steps + ")");

      // Stand up again.
      ctx.StandUp(character);
      int standFrames = 0;
      while (!events.Contains(roam_character_event_type.ROAM_EVENT_STOOD_UP) && standFrames < 150) {
        ctx.Step(dt);
        ++standFrames;
      }
      Check(events.Contains(roam_character_event_type.ROAM_EVENT_STOOD_UP), "event STOOD_UP after StandUp (" + standFrames + " frames)");
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "StandUp while standing", () => ctx.StandUp(character));

      // The recorded walk as a clip, exported as glTF.
      roam_clip clip = ctx.CreateClip(ROAM_RUNTIME_FPS, rootTrack.ToArray(), rotationTrack.ToArray());
      roam_clip_info clipInfo = ctx.GetClipInfo(clip);
      Check(clipInfo.frame_count == steps && Math.Abs(clipInfo.fps - ROAM_RUNTIME_FPS) < 1e-3f, "the recorded clip has " + steps + " frames");
      var clipPose = new RoamPose();
      ctx.GetClipPose(clip, clipInfo.frame_count - 1, clipPose);
      Check(Distance(clipPose.RootTranslation, rootTrack[rootTrack.Count - 3], rootTrack[rootTrack.Count - 2], rootTrack[rootTrack.Count - 1]) < 0.02f,
            "the clip's last frame has the recorded hips");
      string glb = Path.Combine(outDir, "csharp_sit.glb");
      if (File.Exists(glb)) File.Delete(glb);
      ctx.ExportClip(clip, glb);
      Check(File.Exists(glb) && new FileInfo(glb).Length > 1000, "the clip exported as " + glb);
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "GetClipPose past the end", () => ctx.GetClipPose(clip, clipInfo.frame_count, clipPose));
      ctx.DestroyClip(clip);
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "a destroyed clip", () => ctx.DestroyClip(clip));
      Check(clip.id != 0, "(clip handle kept for the stale check)");

      // Bad input and stale handles.
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "Step(NaN)", () => ctx.Step(float.NaN));
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "Step(0)", () => ctx.Step(0f));
      Expect(roam_result.ROAM_ERROR_BUFFER_TOO_SMALL, "a 3-joint pose buffer", () => ctx.GetPose(character, new RoamPose(3)));
      var control = roam_character_control.Default();
      control.speed = 10f;
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "speed 10 m/s", () => ctx.SetControl(character, control));
      roam_character_state wrongState = roam_character_state.Default();
      wrongState.struct_size -= 4;
      Check(roam_character_get_state(ctx.NativeHandle, character, &wrongState) == roam_result.ROAM_ERROR_STRUCT_SIZE, "a short state struct is refused");

      ctx.DestroyCharacter(character);
      logged.Clear();
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "GetState on a destroyed character", () => ctx.GetState(character));
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "DestroyCharacter twice", () => ctx.DestroyCharacter(character));
      Check(logged.Contains(roam_log_item.ROAM_LOG_ITEM_STALE_HANDLE), "the safe logger heard STALE_HANDLE");

      ctx.ReleaseGoal(ticket);
      roam_goal_result stale = roam_goal_result.Default();
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "PollGoal on a released ticket", () => ctx.PollGoal(ticket, ref stale));

      // A cancelled request reports its status through Poll without throwing.
      roam_goal_ticket cancelled = ctx.SubmitGoal(goalDesc);
      ctx.CancelGoal(cancelled);
      roam_goal_result cancelledResult = roam_goal_result.Default();
      roam_result final = ctx.WaitGoal(cancelled, 10000, ref cancelledResult);
      Check((final == roam_result.ROAM_ERROR_CANCELLED || final == roam_result.ROAM_OK) && cancelledResult.status == final,
            "a cancelled goal ends with its own status, not an exception: " + final);
      ctx.ReleaseGoal(cancelled);

      ctx.DestroyObject(chair);
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "DestroyObject twice", () => ctx.DestroyObject(chair));
      Expect(roam_result.ROAM_ERROR_INVALID_HANDLE, "SubmitGoal on a destroyed object", () => ctx.SubmitGoal(goalDesc));

      // The canonical skeleton as a host rig: names, parents and rest offsets through
      // roam_host_skeleton, the names exactly as roam_get_skeleton reports them.
      roam_skeleton_info skeleton = ctx.GetSkeleton();
      var host = new RoamHostSkeleton {
        Names = new string[skeleton.joint_count],
        Parents = new int[skeleton.joint_count],
        RestTranslations = new float[skeleton.joint_count * 3]
      };
      for (int j = 0; j < skeleton.joint_count; ++j) {
        host.Names[j] = skeleton.GetName(j);
        host.Parents[j] = skeleton.parents[j];
        for (int i = 0; i < 3; ++i) host.RestTranslations[3 * j + i] = skeleton.rest_offsets[3 * j + i];
      }
      roam_character rigged = ctx.CreateCharacter(roam_character_desc.Default(), hostSkeleton: host);
      ctx.Step(dt);
      var hostPose = new RoamPose(host.JointCount);
      ctx.GetPose(rigged, hostPose);
      Check(hostPose.JointCount == host.JointCount && AllFinite(hostPose.ModelPositions, hostPose.JointCount * 3),
            "a character on a host rig gives a finite pose of " + hostPose.JointCount + " joints");
      host.Parents[0] = 0;  // not -1: refused with the reason
      Expect(roam_result.ROAM_ERROR_INVALID_ARGUMENT, "a host rig whose root has a parent", () => ctx.CreateCharacter(roam_character_desc.Default(), hostSkeleton: host));

      // An exception thrown by a handler inside a native call surfaces after the call returns.
      throwFromLogger = true;
      bool rethrown = false;
      try {
        ctx.DestroyObject(chair);
      } catch (InvalidOperationException e) {
        rethrown = e.Message == "thrown by the logger";
      }
      Check(rethrown, "the logger's exception is rethrown after the native call");

      logged.Clear();
      ctx.Dispose();
      Check(logged.Contains(roam_log_item.ROAM_LOG_ITEM_CONTEXT_DESTROYED) && ctx.IsDisposed, "Dispose destroys the context");
      bool disposed = false;
      try {
        ctx.Step(dt);
      } catch (ObjectDisposedException) {
        disposed = true;
      }
      Check(disposed, "a disposed context throws ObjectDisposedException");
      Console.WriteLine(string.Format(CultureInfo.InvariantCulture,
                                      "goal solved in {0:F0} ms ({1} iterations, energy {2:F3}, reference '{3}'); seated at frame {4} after {5} steps; stood up in {6} frames",
                                      solveMs, goal.iterations, goal.energy, goal.GetReferenceName(), seatedFrame, steps, standFrames));
      return string.Format(CultureInfo.InvariantCulture, "goal {0:F0} ms, seated at frame {1}, hips {2:F3} m from the goal", solveMs, seatedFrame, endDistance);
    }  // using: a second Dispose is harmless
  }

  // A context nobody disposes: its finalizer destroys it, and nothing crashes.
  private static void ForgottenContext() {
    int calls = 0;
    Action forget = () => { new RoamContext(null, (l, i, m) => ++calls); };
    forget();
    GC.Collect();
    GC.WaitForPendingFinalizers();
    GC.Collect();
    Check(calls >= 1, "a forgotten context logged its creation and was finalized quietly");
  }
}
