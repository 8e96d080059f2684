/* Chapter 8's yardstick: Embree 3 traces the same torus from the same camera as
 * `ch08_acceleration --mesh bench-torus --primary-only`, and prints one JSON object with the
 * figures chapter 8 prints (build time, single-ray and 16-ray-packet throughput, hierarchy
 * bytes, peak memory, the hit checksum), and its native 8-ray packets' throughput too. Built only by benches/embree_compare.sh, against
 * Debian's libembree-dev; the crate never links it.
 *
 *   embree_side --triangles N --width W --height H --reps R --threads T
 */
#include <embree3/rtcore.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, n, sizeof *v, by_value);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The torus as src/geometry/shapes.rs `bench_torus` builds it: every coordinate in double,
 * stored as float, triangles in the same order (ids match chapter 8's). */
typedef struct {
  float *xyz;
  unsigned *abc;
  size_t vertices, triangles;
} Mesh;

static Mesh bench_torus(size_t target) {
  size_t nv = (size_t)llround(sqrt((double)target / 4.0));
  if (nv < 3) nv = 3;
  size_t nu = 2 * nv;
  /* One float of padding: Embree reads the last vertex as 16 bytes. */
  Mesh m = {malloc((nu * nv * 3 + 1) * sizeof(float)), malloc(2 * nu * nv * 3 * sizeof(unsigned)),
            nu * nv, 2 * nu * nv};
  double sa = sin(30.0 * M_PI / 180.0), ca = cos(30.0 * M_PI / 180.0);
  for (size_t i = 0; i < nu; i++)
    for (size_t j = 0; j < nv; j++) {
      double u = 2.0 * M_PI * (double)i / (double)nu, w = 2.0 * M_PI * (double)j / (double)nv;
      double rho = 1.0 + 0.4 * cos(w);
      double x = rho * cos(u), y = rho * sin(u), z = 0.4 * sin(w);
      float *p = m.xyz + 3 * (i * nv + j);
      p[0] = (float)x, p[1] = (float)(y * ca - z * sa), p[2] = (float)(y * sa + z * ca);
    }
  size_t t = 0;
  for (size_t i = 0; i < nu; i++)
    for (size_t j = 0; j < nv; j++) {
      unsigned a = i * nv + j, b = ((i + 1) % nu) * nv + j;
      unsigned c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      unsigned tri[6] = {a, b, c, a, c, d};
      memcpy(m.abc + 3 * t, tri, sizeof tri);
      t += 2;
    }
  return m;
}

/* Bytes Embree holds, counted by its memory monitor. */
static atomic_llong held;
static bool monitor(void *user, ssize_t bytes, bool post) {
  (void)user, (void)post;
  atomic_fetch_add(&held, (long long)bytes);
  return true;
}

static RTCScene build(RTCDevice device, const Mesh *m, double *ms, long long *accel_bytes) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m->xyz, 0,
                             3 * sizeof(float), m->vertices);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m->abc, 0,
                             3 * sizeof(unsigned), m->triangles);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  long long before = atomic_load(&held);
  double start = now_ms();
  rtcCommitScene(scene);
  *ms = now_ms() - start;
  *accel_bytes = atomic_load(&held) - before;
  return scene;
}

/* The camera of chapter 8's `Eye::Bench`: eye (0, 0, 4) looking down -z, 45 degrees vertical,
 * directions normalised in float. */
typedef struct {
  int width, height;
  float tan_half;
} Camera;

static void direction(const Camera *c, int x, int y, float d[3]) {
  float aspect = (float)c->width / (float)c->height;
  float px = (((float)x + 0.5f) / (float)c->width * 2.0f - 1.0f) * aspect * c->tan_half;
  float py = (1.0f - ((float)y + 0.5f) / (float)c->height * 2.0f) * c->tan_half;
  float inv = 1.0f / sqrtf(px * px + py * py + 1.0f);
  d[0] = px * inv, d[1] = py * inv, d[2] = -inv;
}

typedef struct {
  long long hits;
  unsigned long long sum_prim;
  double sum_t;
} Checksum;

/* Pixels are traced in tiles of TILE x TILE, row by row inside a tile, tiles left to right in
 * bands of TILE rows: the order chapter 8 traces them in (`by_tiles`), so both tracers see
 * the same coherence. Bands of 4 whole rows made Embree 2-5% slower at 10^5 and 10^6. */
#define TILE 16

typedef struct {
  RTCScene scene;
  const Camera *camera;
  int packets;          /* 0: rtcIntersect1 per pixel; 16: rtcIntersect16 per 4 x 4 block;
                           8: rtcIntersect8 per 4 x 2 half block */
  atomic_int next_band; /* bands of TILE rows, handed out in order */
  Checksum *per_band;
} Pass;

static void record(Checksum *sum, unsigned geom, unsigned prim, float t) {
  if (geom != RTC_INVALID_GEOMETRY_ID) sum->hits++, sum->sum_prim += prim, sum->sum_t += t;
}

static void trace_single(RTCScene scene, struct RTCIntersectContext *ctx, const Camera *c,
                         int x, int y, Checksum *sum) {
  struct RTCRayHit rh;
  float d[3];
  direction(c, x, y, d);
  rh.ray.org_x = 0, rh.ray.org_y = 0, rh.ray.org_z = 4;
  rh.ray.dir_x = d[0], rh.ray.dir_y = d[1], rh.ray.dir_z = d[2];
  rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.time = 0;
  rh.ray.mask = ~0u, rh.ray.id = 0, rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, ctx, &rh);
  record(sum, rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
}

/* A packet of N rays, four pixels wide, at (x0, y0), clipped to the tile ending at (x1, y1):
 * trace_block16 takes a 4 x 4 block, trace_block8 a 4 x 2 half block (Embree's native width on
 * AVX2; its 16-wide packets are emulated there). One definition for both widths, as Embree's
 * packet types differ only in N. */
#define TRACE_BLOCK(N)                                                                         \
  static void trace_block##N(RTCScene scene, struct RTCIntersectContext *ctx, const Camera *c, \
                             int x0, int y0, int x1, int y1, Checksum *sum) {                  \
    struct RTCRayHit##N rh __attribute__((aligned(4 * N)));                                   \
    int valid[N] __attribute__((aligned(4 * N)));                                             \
    for (int k = 0; k < N; k++) {                                                              \
      int x = x0 + k % 4, y = y0 + k / 4;                                                      \
      valid[k] = x < x1 && y < y1 ? -1 : 0;                                                    \
      float d[3] = {0, 0, -1};                                                                 \
      if (valid[k]) direction(c, x, y, d);                                                     \
      rh.ray.org_x[k] = 0, rh.ray.org_y[k] = 0, rh.ray.org_z[k] = 4;                           \
      rh.ray.dir_x[k] = d[0], rh.ray.dir_y[k] = d[1], rh.ray.dir_z[k] = d[2];                  \
      rh.ray.tnear[k] = 0, rh.ray.tfar[k] = INFINITY, rh.ray.time[k] = 0;                      \
      rh.ray.mask[k] = ~0u, rh.ray.id[k] = 0, rh.ray.flags[k] = 0;                             \
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;                                              \
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;                                           \
    }                                                                                          \
    rtcIntersect##N(valid, scene, ctx, &rh);                                                   \
    for (int k = 0; k < N; k++)                                                                \
      if (valid[k]) record(sum, rh.hit.geomID[k], rh.hit.primID[k], rh.ray.tfar[k]);           \
  }
TRACE_BLOCK(16)
TRACE_BLOCK(8)

static void trace_band(Pass *p, int band) {
  const Camera *c = p->camera;
  Checksum sum = {0, 0, 0.0};
  struct RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  /* A 4 x 4 block's rays are coherent: Embree's own advice for primary rays. */
  if (p->packets) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  int y0 = TILE * band, y1 = y0 + TILE < c->height ? y0 + TILE : c->height;
  for (int x0 = 0; x0 < c->width; x0 += TILE) {
    int x1 = x0 + TILE < c->width ? x0 + TILE : c->width;
    if (!p->packets) {
      for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) trace_single(p->scene, &ctx, c, x, y, &sum);
    } else if (p->packets == 8) {
      for (int y = y0; y < y1; y += 2)
        for (int x = x0; x < x1; x += 4) trace_block8(p->scene, &ctx, c, x, y, x1, y1, &sum);
    } else {
      for (int y = y0; y < y1; y += 4)
        for (int x = x0; x < x1; x += 4) trace_block16(p->scene, &ctx, c, x, y, x1, y1, &sum);
    }
  }
  p->per_band[band] = sum;
}

static void *worker(void *arg) {
  Pass *p = arg;
  int bands = (p->camera->height + TILE - 1) / TILE;
  for (int b; (b = atomic_fetch_add(&p->next_band, 1)) < bands;) trace_band(p, b);
  return NULL;
}

/* One pass over every pixel on `threads` threads; the checksum is summed in band order so it
 * is the same for any thread count. */
static double trace(RTCScene scene, const Camera *c, int packets, int threads, Checksum *out) {
  int bands = (c->height + TILE - 1) / TILE;
  Pass p = {scene, c, packets, 0, calloc(bands, sizeof(Checksum))};
  pthread_t tid[64];
  double start = now_ms();
  for (int i = 1; i < threads; i++) pthread_create(&tid[i], NULL, worker, &p);
  worker(&p);
  for (int i = 1; i < threads; i++) pthread_join(tid[i], NULL);
  double ms = now_ms() - start;
  Checksum s = {0, 0, 0.0};
  for (int b = 0; b < bands; b++)
    s.hits += p.per_band[b].hits, s.sum_prim += p.per_band[b].sum_prim,
        s.sum_t += p.per_band[b].sum_t;
  free(p.per_band);
  *out = s;
  return ms;
}

/* Median Mrays/s of `reps` passes after one warm-up pass. */
static double mrays(RTCScene scene, const Camera *c, int packets, int threads, int reps,
                    Checksum *sum) {
  double ms[64];
  trace(scene, c, packets, threads, sum);
  for (int r = 0; r < reps; r++) ms[r] = trace(scene, c, packets, threads, sum);
  return (double)c->width * c->height / (median(ms, reps) * 1e3);
}

static long arg(int argc, char **argv, const char *name, long fallback) {
  for (int i = 1; i + 1 < argc; i++)
    if (!strcmp(argv[i], name)) return strtol(argv[i + 1], NULL, 10);
  return fallback;
}

int main(int argc, char **argv) {
  long triangles = arg(argc, argv, "--triangles", 1000000);
  int width = arg(argc, argv, "--width", 1024), height = arg(argc, argv, "--height", 768);
  int reps = arg(argc, argv, "--reps", 5), threads = arg(argc, argv, "--threads", 2);
  if (triangles < 1 || width < 1 || height < 1 || reps < 1 || reps > 64 || threads < 1 ||
      threads > 64) {
    fprintf(stderr, "embree_side: --triangles, --width, --height > 0; --reps, --threads 1..64\n");
    return 1;
  }
  Mesh m = bench_torus((size_t)triangles);
  /* tan(22.5 degrees) = sqrt(2) - 1, as chapter 8 rounds it. */
  Camera camera = {width, height, (float)(sqrt(2.0) - 1.0)};
  /* One device: TBB's thread count is per process, so a second device with another count
   * would not build on the threads it names. */
  char config[32];
  snprintf(config, sizeof config, "threads=%d", threads);
  RTCDevice device = rtcNewDevice(config);
  if (!device) {
    fprintf(stderr, "embree_side: rtcNewDevice failed (error %d)\n", rtcGetDeviceError(NULL));
    return 1;
  }
  rtcSetDeviceMemoryMonitorFunction(device, monitor, NULL);
  double build_ms[64];
  long long accel = 0;
  for (int r = 0; r < reps; r++) rtcReleaseScene(build(device, &m, &build_ms[r], &accel));
  double ms_nt = median(build_ms, reps);
  RTCScene scene = build(device, &m, &build_ms[0], &accel);
  Checksum single, packet, packet8;
  double single_1t = mrays(scene, &camera, 0, 1, reps, &single);
  double single_nt = mrays(scene, &camera, 0, threads, reps, &single);
  double packet_1t = mrays(scene, &camera, 16, 1, reps, &packet);
  double packet_nt = mrays(scene, &camera, 16, threads, reps, &packet);
  double packet8_1t = mrays(scene, &camera, 8, 1, reps, &packet8);
  double packet8_nt = mrays(scene, &camera, 8, threads, reps, &packet8);
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  printf("{\"engine\": \"embree %d.%d.%d\", \"triangles\": %zu, \"width\": %d, \"height\": %d, "
         "\"threads\": %d, \"build_ms\": %.3f, "
         "\"mrays_per_s_1t\": %.4f, \"mrays_per_s\": %.4f, "
         "\"mrays_per_s_packet_1t\": %.4f, \"mrays_per_s_packet\": %.4f, "
         "\"mrays_per_s_packet8_1t\": %.4f, \"mrays_per_s_packet8\": %.4f, "
         "\"checksum\": {\"hits\": %lld, \"sum_prim\": %llu, \"sum_t\": %.6f}, "
         "\"packet_checksum\": {\"hits\": %lld, \"sum_prim\": %llu, \"sum_t\": %.6f}, "
         "\"packet8_checksum\": {\"hits\": %lld, \"sum_prim\": %llu, \"sum_t\": %.6f}, "
         "\"accel_bytes\": %lld, \"accel_bytes_per_triangle\": %.3f, "
         "\"peak_memory_bytes\": %ld}\n",
         RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, m.triangles, width, height,
         threads, ms_nt, single_1t, single_nt, packet_1t, packet_nt, packet8_1t, packet8_nt,
         single.hits, single.sum_prim, single.sum_t, packet.hits, packet.sum_prim, packet.sum_t,
         packet8.hits, packet8.sum_prim, packet8.sum_t, accel,
         (double)accel / (double)m.triangles, usage.ru_maxrss * 1024L);
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  free(m.xyz);
  free(m.abc);
  return 0;
}
