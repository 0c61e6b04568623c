/* Compiled core of the decomposed lattice search of fdi/mso/mtes.py.
 *
 * It mirrors the Python reference (CircuitSearch) step for step: the dominator pass that
 * gives every equivalence class at once, the split into independent parts of M / N, the
 * forced-set cut, the re-covering of a removed class's shared unknown. The Python module
 * docstring states the mathematics; this file only changes the data structures (bitsets of
 * 64-bit words, flat arrays) and keeps the search as an explicit stack so that it can stop
 * after any node and resume (streaming, memory O(depth)).
 *
 * Entry points (called through ctypes by fdi/mso/native.py):
 *   cs_new / cs_free             the lumped root structure of one search
 *   en_new / en_free / en_next   resumable depth-first enumeration of the circuits
 *   st_build / st_count ...      strata of the count estimator (exact expansion to a depth)
 *   st_walks                     independent lattice walks below one stratum
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

typedef uint64_t u64;

/* FIXED_W (1, 2, 3, 4) compiles a variant for bitsets of exactly that many words, so that
 * every bitset loop unrolls; 0 is the generic build. */
#ifndef FIXED_W
#define FIXED_W 0
#endif
#define WORDS(S) (FIXED_W ? FIXED_W : (S)->W)

/* ---------------------------------------------------------------- bitsets */

static inline int bs_any(const u64 *a, int W) {
    for (int i = 0; i < W; i++)
        if (a[i]) return 1;
    return 0;
}
static inline int bs_meets(const u64 *a, const u64 *b, int W) {
    for (int i = 0; i < W; i++)
        if (a[i] & b[i]) return 1;
    return 0;
}
static inline int bs_eq(const u64 *a, const u64 *b, int W) {
    for (int i = 0; i < W; i++)
        if (a[i] != b[i]) return 0;
    return 1;
}
static inline int bs_test(const u64 *a, int r) { return (int)((a[r >> 6] >> (r & 63)) & 1u); }
static inline void bs_set(u64 *a, int r) { a[r >> 6] |= (u64)1 << (r & 63); }
static inline void bs_zero(u64 *a, int W) { memset(a, 0, sizeof(u64) * (size_t)W); }
static inline void bs_copy(u64 *d, const u64 *s, int W) { memcpy(d, s, sizeof(u64) * (size_t)W); }
static inline void bs_or(u64 *d, const u64 *s, int W) {
    for (int i = 0; i < W; i++) d[i] |= s[i];
}
static inline int bs_popcount(const u64 *a, int W) {
    int n = 0;
    for (int i = 0; i < W; i++) n += __builtin_popcountll(a[i]);
    return n;
}
static inline int bs_lowest(const u64 *a, int W) {
    for (int i = 0; i < W; i++)
        if (a[i]) return i * 64 + __builtin_ctzll(a[i]);
    return -1;
}
/* rows of a bitset into out[], ascending; returns how many */
static int bs_list(const u64 *a, int W, int *out) {
    int n = 0;
    for (int i = 0; i < W; i++) {
        u64 x = a[i];
        while (x) {
            out[n++] = i * 64 + __builtin_ctzll(x);
            x &= x - 1;
        }
    }
    return n;
}

/* ---------------------------------------------------------------- structure */

typedef struct {
    int n, ncols, W;
    int *rptr, *ridx;  /* columns of every row (CSR) */
    u64 *crows;        /* rows of every column, ncols * W */
    u64 *fault, *nmask, *all;
    int *root_r2c, *root_c2r;
    /* workspace of one node analysis (the search is single-threaded per structure) */
    u64 *dom, *reach, *tops, *tmp, *sel;
    int *queue, *rows, *rows2, *slot, *pending;
    char *queued;
    int *parent_c, *parent_r, *seen_c, *seen_r, *frontier, *next;
    int stamp_c, stamp_r;
    u64 *groups;  /* up to n groups, W each */
    /* independence test state */
    int *ir2c, *ic2r;
    u64 *failed;
    /* strata of the estimator */
    int n_strata, cap_strata;
    struct Stratum *strata;
    double fixed;     /* exact part of the estimate found while building the strata */
    long long nodes;  /* node analyses made while building the strata */
} Search;

typedef struct Stratum {
    u64 *p;
    int *r2c, *c2r;
    int plen;        /* prefix length */
    double *factor;  /* per prefix level: multiplier numerator (1 for exact levels) */
    int *nk;         /* per prefix level: number of classes */
    u64 *masks;      /* per prefix level: nk fault masks (W each), concatenated */
} Stratum;

static void *xcalloc(size_t n, size_t s) {
    void *p = calloc(n ? n : 1, s ? s : 1);
    return p;
}

void cs_free(Search *S);

Search *cs_new(int n, int ncols, const int *rptr, const int *ridx, const unsigned char *is_fault,
               const int *r2c, const int *c2r) {
    int W = (n + 63) / 64;
    if (W < 1) W = 1;
    if (FIXED_W && W != FIXED_W) return NULL;
    Search *S = (Search *)xcalloc(1, sizeof(Search));
    S->n = n;
    S->ncols = ncols;
    S->W = W;
    S->rptr = (int *)xcalloc((size_t)n + 1, sizeof(int));
    memcpy(S->rptr, rptr, sizeof(int) * ((size_t)n + 1));
    S->ridx = (int *)xcalloc((size_t)rptr[n], sizeof(int));
    memcpy(S->ridx, ridx, sizeof(int) * (size_t)rptr[n]);
    S->crows = (u64 *)xcalloc((size_t)ncols * W, sizeof(u64));
    for (int r = 0; r < n; r++)
        for (int k = rptr[r]; k < rptr[r + 1]; k++) bs_set(S->crows + (size_t)ridx[k] * W, r);
    S->fault = (u64 *)xcalloc(W, sizeof(u64));
    S->nmask = (u64 *)xcalloc(W, sizeof(u64));
    S->all = (u64 *)xcalloc(W, sizeof(u64));
    for (int r = 0; r < n; r++) {
        bs_set(S->all, r);
        if (is_fault[r]) bs_set(S->fault, r);
        else bs_set(S->nmask, r);
    }
    S->root_r2c = (int *)xcalloc(n, sizeof(int));
    S->root_c2r = (int *)xcalloc(ncols, sizeof(int));
    memcpy(S->root_r2c, r2c, sizeof(int) * (size_t)n);
    memcpy(S->root_c2r, c2r, sizeof(int) * (size_t)ncols);
    S->dom = (u64 *)xcalloc((size_t)n * W, sizeof(u64));
    S->reach = (u64 *)xcalloc((size_t)n * W, sizeof(u64));
    S->tops = (u64 *)xcalloc(W, sizeof(u64));
    S->tmp = (u64 *)xcalloc(W, sizeof(u64));
    S->sel = (u64 *)xcalloc(W, sizeof(u64));
    S->failed = (u64 *)xcalloc(W, sizeof(u64));
    S->groups = (u64 *)xcalloc((size_t)(n + 1) * W, sizeof(u64));
    S->queue = (int *)xcalloc((size_t)n + 1, sizeof(int));
    S->rows = (int *)xcalloc(n, sizeof(int));
    S->rows2 = (int *)xcalloc(n, sizeof(int));
    S->pending = (int *)xcalloc(n, sizeof(int));
    S->slot = (int *)xcalloc(n, sizeof(int));
    S->queued = (char *)xcalloc(n, 1);
    S->parent_c = (int *)xcalloc(ncols, sizeof(int));
    S->parent_r = (int *)xcalloc(n, sizeof(int));
    S->seen_c = (int *)xcalloc(ncols, sizeof(int));
    S->seen_r = (int *)xcalloc(n, sizeof(int));
    int m = n > ncols ? n : ncols;
    S->frontier = (int *)xcalloc((size_t)m + 1, sizeof(int));
    S->next = (int *)xcalloc((size_t)m + 1, sizeof(int));
    S->ir2c = (int *)xcalloc(n, sizeof(int));
    S->ic2r = (int *)xcalloc(ncols, sizeof(int));
    return S;
}

static void free_strata(Search *S) {
    for (int i = 0; i < S->n_strata; i++) {
        Stratum *t = &S->strata[i];
        free(t->p);
        free(t->r2c);
        free(t->c2r);
        free(t->factor);
        free(t->nk);
        free(t->masks);
    }
    free(S->strata);
    S->strata = NULL;
    S->n_strata = S->cap_strata = 0;
}

void cs_free(Search *S) {
    if (!S) return;
    free_strata(S);
    void *ptrs[] = {S->rptr,   S->ridx,     S->crows,  S->fault,  S->nmask,    S->all,    S->root_r2c,
                    S->root_c2r, S->dom,    S->reach,  S->tops,   S->tmp,      S->sel,    S->failed,
                    S->groups, S->queue,    S->rows,   S->rows2,  S->pending,  S->slot,   S->queued,
                    S->parent_c, S->parent_r, S->seen_c, S->seen_r, S->frontier, S->next, S->ir2c,
                    S->ic2r};
    for (size_t i = 0; i < sizeof(ptrs) / sizeof(ptrs[0]); i++) free(ptrs[i]);
    free(S);
}

int cs_words(const Search *S) { return S->W; }

/* fresh marks for the column and row "seen" arrays (no clearing between searches) */
static inline int new_stamp_c(Search *S) {
    if (++S->stamp_c == 0x7fffffff) {
        memset(S->seen_c, 0, sizeof(int) * (size_t)S->ncols);
        S->stamp_c = 1;
    }
    return S->stamp_c;
}
static inline int new_stamp_r(Search *S) {
    if (++S->stamp_r == 0x7fffffff) {
        memset(S->seen_r, 0, sizeof(int) * (size_t)S->n);
        S->stamp_r = 1;
    }
    return S->stamp_r;
}

/* ---------------------------------------------------------------- matchings */

/* _augment_from_row: BFS from the free row r0 over columns; augments in place. */
static int augment_from_row(Search *S, int r0, int *r2c, int *c2r) {
    const int *rptr = S->rptr, *ridx = S->ridx;
    int st = new_stamp_c(S);
    int *front = S->frontier, *nxt = S->next;
    int nf = 1, nn;
    front[0] = r0;
    while (nf) {
        nn = 0;
        for (int i = 0; i < nf; i++) {
            int r = front[i];
            for (int k = rptr[r]; k < rptr[r + 1]; k++) {
                int c = ridx[k];
                if (S->seen_c[c] == st) continue;
                S->seen_c[c] = st;
                S->parent_c[c] = r;
                int r2 = c2r[c];
                if (r2 < 0) {
                    for (;;) {
                        int rr = S->parent_c[c];
                        int prev = r2c[rr];
                        r2c[rr] = c;
                        c2r[c] = rr;
                        if (rr == r0) return 1;
                        c = prev;
                    }
                }
                nxt[nn++] = r2;
            }
        }
        int *t = front;
        front = nxt;
        nxt = t;
        nf = nn;
    }
    return 0;
}

/* _augment_from_col: cover the unmatched column x by an alternating path to a free row of p. */
static int augment_from_col(Search *S, int x, const u64 *p, int *r2c, int *c2r) {
    const int W = WORDS(S);
    int str = new_stamp_r(S), stc = new_stamp_c(S);
    int *front = S->frontier, *nxt = S->next;
    int nf = 1, nn;
    front[0] = x;
    S->seen_c[x] = stc;
    while (nf) {
        nn = 0;
        for (int i = 0; i < nf; i++) {
            int c = front[i];
            const u64 *cr = S->crows + (size_t)c * W;
            for (int w = 0; w < W; w++) {
                u64 bits = cr[w] & p[w];
                while (bits) {
                    int r = w * 64 + __builtin_ctzll(bits);
                    bits &= bits - 1;
                    if (S->seen_r[r] == str) continue;
                    S->seen_r[r] = str;
                    S->parent_r[r] = c;
                    int c2 = r2c[r];
                    if (c2 < 0) {
                        for (;;) {
                            int cc = S->parent_r[r];
                            int prev = c2r[cc];
                            r2c[r] = cc;
                            c2r[cc] = r;
                            if (prev < 0) return 1;
                            r = prev;
                        }
                    }
                    if (S->seen_c[c2] != stc) {
                        S->seen_c[c2] = stc;
                        nxt[nn++] = c2;
                    }
                }
            }
        }
        int *t = front;
        front = nxt;
        nxt = t;
        nf = nn;
    }
    return 0;
}

/* ---------------------------------------------------------------- node analysis */

/* _propagate: dominator sets and free-row reach sets in the alternating digraph of p. */
static void propagate(Search *S, const int *rows, int nrows, const int *r2c, const int *c2r) {
    const int W = WORDS(S);
    const int n = S->n;
    u64 *dom = S->dom, *reach = S->reach;
    int *q = S->queue;
    int head = 0, tail = 0, cnt = 0, qn = n + 1;
    for (int i = 0; i < nrows; i++) {
        int r = rows[i];
        u64 *d = dom + (size_t)r * W;
        for (int w = 0; w < W; w++) d[w] = ~(u64)0;
        bs_zero(reach + (size_t)r * W, W);
        S->queued[r] = 0;
    }
    for (int i = 0; i < nrows; i++) {
        int f = rows[i];
        if (r2c[f] >= 0) continue;
        u64 *d = dom + (size_t)f * W;
        bs_zero(d, W);
        bs_set(d, f);
        u64 *rc = reach + (size_t)f * W;
        bs_zero(rc, W);
        bs_set(rc, f);
        S->queued[f] = 1;
        q[tail] = f;
        if (++tail == qn) tail = 0;
        cnt++;
    }
    const int *rptr = S->rptr, *ridx = S->ridx;
    while (cnt) {
        int r = q[head];
        if (++head == qn) head = 0;
        cnt--;
        S->queued[r] = 0;
        const u64 *qr = reach + (size_t)r * W;
        const u64 *dr = dom + (size_t)r * W;
        int own = r2c[r];
        for (int k = rptr[r]; k < rptr[r + 1]; k++) {
            int c = ridx[k];
            if (c == own) continue;
            int s = c2r[c];
            u64 *qs = reach + (size_t)s * W;
            u64 *ds = dom + (size_t)s * W;
            int changed = 0;
            for (int w = 0; w < W; w++) {
                u64 nq = qr[w] | qs[w];
                if (nq != qs[w]) {
                    qs[w] = nq;
                    changed = 1;
                }
                u64 nd = dr[w];
                if (w == (s >> 6)) nd |= (u64)1 << (s & 63);
                nd &= ds[w];
                if (nd != ds[w]) {
                    ds[w] = nd;
                    changed = 1;
                }
            }
            if (changed && !S->queued[s]) {
                S->queued[s] = 1;
                q[tail] = s;
                if (++tail == qn) tail = 0;
                cnt++;
            }
        }
    }
}

enum { DEAD = 0, PARTS = 1, CLASSES = 2 };

/* Result of one node analysis. */
typedef struct {
    int kind;
    int count;      /* parts or fault classes */
    u64 *a;         /* parts: row bitsets; classes: fault masks (count * W) */
    u64 *b;         /* classes: all-row masks (count * W) */
    u64 *free_mask; /* W */
    u64 *free_n;    /* W */
} Analysis;

/* _analyse: parts of M' (when two or more), else its fault classes sorted by lowest row.
 * req may be NULL (nothing forced). The lists in A must hold n entries. */
static void analyse(Search *S, const u64 *p, const int *r2c, const int *c2r, const u64 *req,
                    Analysis *A) {
    const int W = WORDS(S);
    const int n = S->n;
    int *rows = S->rows;
    int nrows = bs_list(p, W, rows);
    propagate(S, rows, nrows, r2c, c2r);
    u64 *free_mask = A->free_mask, *free_n = A->free_n;
    bs_zero(free_mask, W);
    for (int i = 0; i < nrows; i++)
        if (r2c[rows[i]] < 0) bs_set(free_mask, rows[i]);
    u64 ff[W];
    for (int w = 0; w < W; w++) {
        free_n[w] = free_mask[w] & S->nmask[w];
        ff[w] = free_mask[w] & S->fault[w];
    }
    /* components of M': merge free fault rows whose fundamental circuits meet */
    u64 *groups = S->groups;
    int ng = 0;
    u64 qv[W];
    for (int i = 0; i < nrows; i++) {
        int b = rows[i];
        if (!bs_test(S->fault, b)) continue;
        const u64 *rb = S->reach + (size_t)b * W;
        for (int w = 0; w < W; w++) qv[w] = rb[w] & ff[w];
        /* merged = q | every group meeting q; the rest keep their order */
        int keep = 0;
        for (int g = 0; g < ng; g++) {
            u64 *gg = groups + (size_t)g * W;
            if (bs_meets(gg, qv, W)) {
                bs_or(qv, gg, W);
            } else {
                if (keep != g) bs_copy(groups + (size_t)keep * W, gg, W);
                keep++;
            }
        }
        bs_copy(groups + (size_t)keep * W, qv, W);
        ng = keep + 1;
    }
    if (req && bs_any(req, W)) {
        int kept = 0, req_rows[n];
        int nreq = bs_list(req, W, req_rows);
        for (int g = 0; g < ng; g++) {
            u64 *gg = groups + (size_t)g * W;
            int hit = 0;
            for (int i = 0; i < nreq && !hit; i++)
                if (bs_meets(S->reach + (size_t)req_rows[i] * W, gg, W)) hit = 1;
            if (hit) {
                if (kept != g) bs_copy(groups + (size_t)kept * W, gg, W);
                kept++;
            }
        }
        ng = kept;
        if (ng != 1) {
            A->kind = DEAD;
            return;
        }
    }
    if (ng == 0) {
        A->kind = DEAD;
        return;
    }
    int split = ng > 1;
    if (!split) {
        for (int w = 0; w < W; w++)
            if (ff[w] & ~groups[w]) split = 1;
    }
    if (split) {
        /* canonical order: by lowest free fault row of the group (insertion sort) */
        int key[ng > 0 ? ng : 1], order[ng > 0 ? ng : 1];
        for (int g = 0; g < ng; g++) {
            key[g] = bs_lowest(groups + (size_t)g * W, W);
            order[g] = g;
            for (int h = g; h > 0 && key[order[h - 1]] > key[order[h]]; h--) {
                int t = order[h];
                order[h] = order[h - 1];
                order[h - 1] = t;
            }
        }
        for (int gi = 0; gi < ng; gi++) {
            const u64 *gg = groups + (size_t)order[gi] * W;
            u64 *pk = A->a + (size_t)gi * W;
            for (int w = 0; w < W; w++) S->sel[w] = free_n[w] | gg[w];
            bs_zero(pk, W);
            for (int i = 0; i < nrows; i++) {
                int r = rows[i];
                if (bs_meets(S->reach + (size_t)r * W, S->sel, W)) bs_set(pk, r);
            }
        }
        A->kind = PARTS;
        A->count = ng;
        return;
    }
    /* classes: rows with the same top dominator (dom[t] == {t}) */
    u64 *tops = S->tops;
    bs_zero(tops, W);
    for (int i = 0; i < nrows; i++) {
        int r = rows[i];
        const u64 *d = S->dom + (size_t)r * W;
        int single = 1;
        for (int w = 0; w < W && single; w++) {
            u64 want = (w == (r >> 6)) ? ((u64)1 << (r & 63)) : 0;
            if (d[w] != want) single = 0;
        }
        if (single) bs_set(tops, r);
    }
    int k = 0;
    int *slot = S->slot;
    for (int i = 0; i < nrows; i++) slot[rows[i]] = -1;
    for (int i = 0; i < nrows; i++) {
        int r = rows[i];
        const u64 *d = S->dom + (size_t)r * W;
        int t = -1;
        for (int w = 0; w < W; w++) {
            u64 x = d[w] & tops[w];
            if (x) {
                t = w * 64 + __builtin_ctzll(x);
                break;
            }
        }
        if (t < 0) continue; /* not reached: cannot happen in a PSO set */
        if (slot[t] < 0) {
            slot[t] = k;
            bs_zero(A->a + (size_t)k * W, W);
            bs_zero(A->b + (size_t)k * W, W);
            k++;
        }
        int s = slot[t];
        bs_set(A->b + (size_t)s * W, r);
        if (bs_test(S->fault, r)) bs_set(A->a + (size_t)s * W, r);
    }
    /* keep the classes with a fault row, sorted by their lowest fault row */
    int m = 0;
    for (int s = 0; s < k; s++) {
        if (!bs_any(A->a + (size_t)s * W, W)) continue;
        if (m != s) {
            bs_copy(A->a + (size_t)m * W, A->a + (size_t)s * W, W);
            bs_copy(A->b + (size_t)m * W, A->b + (size_t)s * W, W);
        }
        m++;
    }
    u64 ta[W], tb[W];
    for (int i = 1; i < m; i++) {
        int key = bs_lowest(A->a + (size_t)i * W, W);
        bs_copy(ta, A->a + (size_t)i * W, W);
        bs_copy(tb, A->b + (size_t)i * W, W);
        int j = i - 1;
        while (j >= 0 && bs_lowest(A->a + (size_t)j * W, W) > key) {
            bs_copy(A->a + (size_t)(j + 1) * W, A->a + (size_t)j * W, W);
            bs_copy(A->b + (size_t)(j + 1) * W, A->b + (size_t)j * W, W);
            j--;
        }
        bs_copy(A->a + (size_t)(j + 1) * W, ta, W);
        bs_copy(A->b + (size_t)(j + 1) * W, tb, W);
    }
    A->kind = CLASSES;
    A->count = m;
}

/* ---------------------------------------------------------------- independence in M' */

/* _Independence.__init__: the node's matching restricted to the fault-free rows of p. */
static void indep_init(Search *S, const u64 *p, const int *r2c) {
    const int W = WORDS(S);
    for (int r = 0; r < S->n; r++) S->ir2c[r] = -1;
    for (int c = 0; c < S->ncols; c++) S->ic2r[c] = -1;
    bs_zero(S->failed, W);
    for (int w = 0; w < W; w++) {
        u64 x = p[w] & S->nmask[w];
        while (x) {
            int r = w * 64 + __builtin_ctzll(x);
            x &= x - 1;
            int c = r2c[r];
            if (c >= 0) {
                S->ir2c[r] = c;
                S->ic2r[c] = r;
            }
        }
    }
}

/* _Independence.add: False if the rows added so far became dependent. */
static int indep_add(Search *S, const u64 *rowsbits, const int *base_r2c) {
    const int W = WORDS(S);
    int ok = 1, np = 0;
    int *pending = S->pending;
    for (int w = 0; w < W; w++) {
        u64 x = rowsbits[w];
        while (x) {
            int r = w * 64 + __builtin_ctzll(x);
            x &= x - 1;
            int c = base_r2c[r];
            if (c >= 0 && S->ic2r[c] < 0) {
                S->ir2c[r] = c;
                S->ic2r[c] = r;
            } else {
                pending[np++] = r;
            }
        }
    }
    for (int i = 0; i < np; i++) {
        if (!augment_from_row(S, pending[i], S->ir2c, S->ic2r)) {
            bs_set(S->failed, pending[i]);
            ok = 0;
        }
    }
    return ok;
}

/* _Independence.circuit_equal_to: 1 and the circuit's rows in out when the rows added form a
 * circuit of M', else 0. */
static int indep_circuit(Search *S, const u64 *added, const u64 *free_n, u64 *out) {
    const int W = WORDS(S);
    if (bs_popcount(S->failed, W) >= 2) return 0;
    u64 *seen = out;
    for (int w = 0; w < W; w++) seen[w] = free_n[w] | S->failed[w];
    int stc = new_stamp_c(S);
    int *front = S->frontier, *nxt = S->next;
    int nf = bs_list(seen, W, front), nn;
    const int *rptr = S->rptr, *ridx = S->ridx;
    while (nf) {
        nn = 0;
        for (int i = 0; i < nf; i++) {
            int r = front[i];
            for (int k = rptr[r]; k < rptr[r + 1]; k++) {
                int c = ridx[k];
                if (S->seen_c[c] == stc) continue;
                S->seen_c[c] = stc;
                int s = S->ic2r[c];
                if (s >= 0 && !bs_test(seen, s)) {
                    bs_set(seen, s);
                    nxt[nn++] = s;
                }
            }
        }
        int *t = front;
        front = nxt;
        nxt = t;
        nf = nn;
    }
    for (int w = 0; w < W; w++)
        if ((seen[w] & S->fault[w]) != added[w]) return 0;
    return 1;
}

/* ---------------------------------------------------------------- frames */

typedef struct {
    u64 *p, *req, *forced, *circuit;
    int *r2c, *c2r;
    Analysis A;
    int kind, nchild, next;
} Frame;

static Frame *frame_new(Search *S) {
    const int W = WORDS(S);
    const int n = S->n;
    Frame *F = (Frame *)xcalloc(1, sizeof(Frame));
    F->p = (u64 *)xcalloc(W, sizeof(u64));
    F->req = (u64 *)xcalloc(W, sizeof(u64));
    F->forced = (u64 *)xcalloc(W, sizeof(u64));
    F->circuit = (u64 *)xcalloc(W, sizeof(u64));
    F->r2c = (int *)xcalloc(n, sizeof(int));
    F->c2r = (int *)xcalloc(S->ncols, sizeof(int));
    F->A.a = (u64 *)xcalloc((size_t)(n + 1) * W, sizeof(u64));
    F->A.b = (u64 *)xcalloc((size_t)(n + 1) * W, sizeof(u64));
    F->A.free_mask = (u64 *)xcalloc(W, sizeof(u64));
    F->A.free_n = (u64 *)xcalloc(W, sizeof(u64));
    return F;
}

static void frame_free(Frame *F) {
    if (!F) return;
    free(F->p);
    free(F->req);
    free(F->forced);
    free(F->circuit);
    free(F->r2c);
    free(F->c2r);
    free(F->A.a);
    free(F->A.b);
    free(F->A.free_mask);
    free(F->A.free_n);
    free(F);
}

/* _remove: the child (P - m) of the node in F, into C (with the given forced rows). */
static void make_removal(Search *S, const Frame *F, const u64 *m, const u64 *forced, Frame *C) {
    const int W = WORDS(S);
    for (int w = 0; w < W; w++) C->p[w] = F->p[w] & ~m[w];
    bs_copy(C->req, forced, W);
    memcpy(C->r2c, F->r2c, sizeof(int) * (size_t)S->n);
    memcpy(C->c2r, F->c2r, sizeof(int) * (size_t)S->ncols);
    if (bs_meets(m, F->A.free_mask, W)) return;
    /* the class's rows were all matched: re-cover the one unknown it shares with the rest */
    int x = -1;
    for (int w = 0; w < W && x < 0; w++) {
        u64 bits = m[w];
        while (bits) {
            int r = w * 64 + __builtin_ctzll(bits);
            bits &= bits - 1;
            int c = F->r2c[r];
            if (bs_meets(S->crows + (size_t)c * W, C->p, W)) {
                x = c;
                break;
            }
        }
    }
    for (int w = 0; w < W; w++) {
        u64 bits = m[w];
        while (bits) {
            int r = w * 64 + __builtin_ctzll(bits);
            bits &= bits - 1;
            int c = C->r2c[r];
            C->r2c[r] = -1;
            C->c2r[c] = -1;
        }
    }
    if (x >= 0) augment_from_col(S, x, C->p, C->r2c, C->c2r);
}

static void make_part(Search *S, const Frame *F, const u64 *pk, int with_req, Frame *C) {
    const int W = WORDS(S);
    bs_copy(C->p, pk, W);
    for (int w = 0; w < W; w++) C->req[w] = with_req ? (F->req[w] & pk[w]) : 0;
    memcpy(C->r2c, F->r2c, sizeof(int) * (size_t)S->n);
    memcpy(C->c2r, F->c2r, sizeof(int) * (size_t)S->ncols);
}

/* CircuitSearch.expand on the node in F: returns 1 and sets F->circuit when a circuit is found
 * at the node; prepares the children (F->kind, F->nchild; F->next = 0). */
static int expand(Search *S, Frame *F) {
    const int W = WORDS(S);
    F->nchild = 0;
    F->next = 0;
    analyse(S, F->p, F->r2c, F->c2r, F->req, &F->A);
    F->kind = F->A.kind;
    if (F->kind == DEAD) return 0;
    if (F->kind == PARTS) {
        F->nchild = F->A.count;
        return 0;
    }
    int k = F->A.count;
    if (k == 1) {
        bs_copy(F->circuit, F->p, W);
        return 0 + 1;
    }
    u64 *req = F->req;
    if (bs_any(req, W)) {
        for (int j = 0; j < k; j++) {
            u64 *fm = F->A.a + (size_t)j * W;
            if (bs_meets(fm, req, W)) bs_or(req, fm, W);
        }
    }
    indep_init(S, F->p, F->r2c);
    if (bs_any(req, W) && !indep_add(S, req, F->r2c)) {
        return indep_circuit(S, req, F->A.free_n, F->circuit);
    }
    /* usable classes: those not meeting req, compacted in place */
    int u = 0;
    for (int j = 0; j < k; j++) {
        u64 *fm = F->A.a + (size_t)j * W;
        if (bs_meets(fm, req, W)) continue;
        if (u != j) {
            bs_copy(F->A.a + (size_t)u * W, fm, W);
            bs_copy(F->A.b + (size_t)u * W, F->A.b + (size_t)j * W, W);
        }
        u++;
    }
    int found = 0;
    u64 forced[W];
    bs_copy(forced, req, W);
    int nchild = 0;
    for (int j = 0; j < u; j++) {
        if (j > 0) {
            const u64 *prev = F->A.a + (size_t)(j - 1) * W;
            bs_or(forced, prev, W);
            if (!indep_add(S, prev, F->r2c)) {
                found = indep_circuit(S, forced, F->A.free_n, F->circuit);
                break;
            }
        }
        nchild++;
    }
    F->nchild = nchild;
    bs_copy(F->forced, req, W); /* running forced set of the next child */
    return found;
}

/* The next child of F into C. */
static void next_child(Search *S, Frame *F, Frame *C) {
    const int W = WORDS(S);
    int j = F->next++;
    if (F->kind == PARTS) {
        make_part(S, F, F->A.a + (size_t)j * W, 1, C);
        return;
    }
    if (j > 0) bs_or(F->forced, F->A.a + (size_t)(j - 1) * W, W);
    make_removal(S, F, F->A.b + (size_t)j * W, F->forced, C);
}

/* ---------------------------------------------------------------- enumeration */

typedef struct {
    Search *S;
    Frame **frames;
    int cap, depth, started, done;
    long long nodes;
} Enum;

static Frame *enum_frame(Enum *E, int d) {
    if (d >= E->cap) {
        int nc = E->cap ? 2 * E->cap : 16;
        while (nc <= d) nc *= 2;
        E->frames = (Frame **)realloc(E->frames, sizeof(Frame *) * (size_t)nc);
        for (int i = E->cap; i < nc; i++) E->frames[i] = NULL;
        E->cap = nc;
    }
    if (!E->frames[d]) E->frames[d] = frame_new(E->S);
    return E->frames[d];
}

/* A new enumeration below the node (p, r2c, c2r) with nothing forced; NULL p: the root. */
static Enum *en_new_req(Search *S, const u64 *p, const int *r2c, const int *c2r, const u64 *req) {
    Enum *E = (Enum *)xcalloc(1, sizeof(Enum));
    E->S = S;
    Frame *F = enum_frame(E, 0);
    bs_copy(F->p, p ? p : S->all, S->W);
    if (req) bs_copy(F->req, req, S->W);
    else bs_zero(F->req, S->W);
    memcpy(F->r2c, r2c ? r2c : S->root_r2c, sizeof(int) * (size_t)S->n);
    memcpy(F->c2r, c2r ? c2r : S->root_c2r, sizeof(int) * (size_t)S->ncols);
    return E;
}

Enum *en_new(Search *S, const u64 *p, const int *r2c, const int *c2r) {
    return en_new_req(S, p, r2c, c2r, NULL);
}

void en_free(Enum *E) {
    if (!E) return;
    for (int i = 0; i < E->cap; i++) frame_free(E->frames[i]);
    free(E->frames);
    free(E);
}

int en_done(const Enum *E) { return E->done; }
long long en_nodes(const Enum *E) { return E->nodes; }

typedef void (*Sink)(void *ctx, const u64 *circuit);

/* Expand nodes until `cap` circuits were emitted, `max_nodes` nodes were expanded in total (-1:
 * no bound) or the search is done. Returns the number of circuits emitted by this call. */
static long long en_run(Enum *E, long long cap, long long max_nodes, Sink sink, void *ctx) {
    Search *S = E->S;
    long long emitted = 0;
    while (!E->done && emitted < cap) {
        Frame *F;
        if (E->started) {
            /* done as soon as no node is left, even with the budget spent */
            while (E->depth > 0 && E->frames[E->depth - 1]->next >= E->frames[E->depth - 1]->nchild)
                E->depth--;
            if (E->depth == 0) {
                E->done = 1;
                break;
            }
        }
        if (max_nodes >= 0 && E->nodes >= max_nodes) break;
        if (!E->started) {
            E->started = 1;
            F = E->frames[0];
            E->depth = 0;
        } else {
            F = enum_frame(E, E->depth);
            next_child(S, E->frames[E->depth - 1], F);
        }
        E->nodes++;
        if (expand(S, F)) {
            sink(ctx, F->circuit);
            emitted++;
        }
        E->depth++;
    }
    return emitted;
}

typedef struct {
    u64 *out;
    int W;
    long long n;
} BufSink;

static void buf_sink(void *ctx, const u64 *c) {
    BufSink *b = (BufSink *)ctx;
    if (b->out) memcpy(b->out + (size_t)b->n * b->W, c, sizeof(u64) * (size_t)b->W);
    b->n++;
}

/* Public: circuits into out (cap * W words; out may be NULL to count only). */
long long en_next(Enum *E, u64 *out, long long cap, long long max_nodes) {
    BufSink b = {out, E->S->W, 0};
    return en_run(E, cap, max_nodes, buf_sink, &b);
}

/* ---------------------------------------------------------------- estimator */

/* xoshiro-style 64-bit generator (splitmix64 steps; Steele, Lea & Flood, OOPSLA 2014) */
static inline u64 splitmix(u64 *s) {
    u64 z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static inline int uniform_int(u64 *s, int k) {
    return (int)(((unsigned __int128)splitmix(s) * (unsigned)k) >> 64);
}

/* the path of a walk: per level a multiplier and the fault masks of its classes */
typedef struct {
    int cap, len;
    double *factor;
    int *nk, *off;
    u64 *masks;
    int mcap, mlen; /* masks used, in words */
} Path;

static void path_push(Path *P, int W, double factor, const u64 *masks, int k) {
    if (P->len >= P->cap) {
        int nc = P->cap ? 2 * P->cap : 32;
        P->factor = (double *)realloc(P->factor, sizeof(double) * (size_t)nc);
        P->nk = (int *)realloc(P->nk, sizeof(int) * (size_t)nc);
        P->off = (int *)realloc(P->off, sizeof(int) * (size_t)nc);
        P->cap = nc;
    }
    if (P->mlen + k * W > P->mcap) {
        int nc = P->mcap ? 2 * P->mcap : 1024;
        while (nc < P->mlen + k * W) nc *= 2;
        P->masks = (u64 *)realloc(P->masks, sizeof(u64) * (size_t)nc);
        P->mcap = nc;
    }
    P->factor[P->len] = factor;
    P->nk[P->len] = k;
    P->off[P->len] = P->mlen;
    memcpy(P->masks + P->mlen, masks, sizeof(u64) * (size_t)k * W);
    P->mlen += k * W;
    P->len++;
}
static void path_pop(Path *P) {
    P->len--;
    P->mlen = P->off[P->len];
}
static void path_free(Path *P) {
    free(P->factor);
    free(P->nk);
    free(P->off);
    free(P->masks);
}

/* weight of a circuit (fault rows c) reached along the path: prod factor_l / a_l(c) */
static double path_weight(const Path *P, int W, const u64 *c) {
    double v = 1.0;
    for (int l = 0; l < P->len; l++) {
        const u64 *m = P->masks + P->off[l];
        int a = 0;
        for (int j = 0; j < P->nk[l]; j++)
            if (!bs_meets(m + (size_t)j * W, c, W)) a++;
        v *= P->factor[l] / (double)a;
    }
    return v;
}

typedef struct {
    Search *S;
    const Path *P;
    double sum;
} WeightSink;

static void weight_sink(void *ctx, const u64 *circuit) {
    WeightSink *ws = (WeightSink *)ctx;
    const int W = WORDS(ws->S);
    u64 c[W];
    for (int w = 0; w < W; w++) c[w] = circuit[w] & ws->S->fault[w];
    ws->sum += path_weight(ws->P, W, c);
}

typedef struct {
    Search *S;
    Frame **frames;
    int cap;
    Path path;
    long long nodes;
    int exact_below;  /* enumerate a node exactly when its nullity in M' is at most this */
    double beta;
    Enum *sub;
} Walker;

static Frame *walker_frame(Walker *K, int d) {
    if (d >= K->cap) {
        int nc = K->cap ? 2 * K->cap : 16;
        while (nc <= d) nc *= 2;
        K->frames = (Frame **)realloc(K->frames, sizeof(Frame *) * (size_t)nc);
        for (int i = K->cap; i < nc; i++) K->frames[i] = NULL;
        K->cap = nc;
    }
    if (!K->frames[d]) K->frames[d] = frame_new(K->S);
    return K->frames[d];
}

/* exact sum of the path weights of the circuits below the node in F */
static double exact_below(Walker *K, Frame *F) {
    Search *S = K->S;
    Enum *E = en_new(S, F->p, F->r2c, F->c2r);
    WeightSink ws = {S, &K->path, 0.0};
    en_run(E, (long long)1 << 62, -1, weight_sink, &ws);
    K->nodes += E->nodes;
    en_free(E);
    return ws.sum;
}

/* value of one walk below the node in frame d (an unbiased estimate of the path-weighted
 * number of circuits below it) */
static double walk_node(Walker *K, int d, u64 *rng) {
    Search *S = K->S;
    const int W = WORDS(S);
    Frame *F = K->frames[d];
    analyse(S, F->p, F->r2c, F->c2r, NULL, &F->A);
    K->nodes++;
    if (F->A.kind == DEAD) return 0.0;
    if (F->A.kind == PARTS) {
        double total = 0.0;
        Frame *C = walker_frame(K, d + 1);
        F = K->frames[d];
        for (int i = 0; i < F->A.count; i++) {
            make_part(S, F, F->A.a + (size_t)i * W, 0, C);
            total += walk_node(K, d + 1, rng);
        }
        return total;
    }
    int k = F->A.count;
    if (k == 1) return path_weight(&K->path, W, F->A.a);
    if (K->exact_below > 0) {
        u64 ff[W];
        for (int w = 0; w < W; w++) ff[w] = F->A.free_mask[w] & S->fault[w];
        if (bs_popcount(ff, W) <= K->exact_below) return exact_below(K, F);
    }
    int j;
    double factor;
    if (K->beta == 0.0) {
        j = uniform_int(rng, k);
        factor = (double)k;
    } else {
        /* importance sampling: q_j proportional to exp(-beta |c_j|), |c_j| in super rows */
        double q[k], tot = 0.0;
        for (int i = 0; i < k; i++) {
            q[i] = exp(-K->beta * (double)bs_popcount(F->A.b + (size_t)i * W, W));
            tot += q[i];
        }
        double u = (double)(splitmix(rng) >> 11) * 0x1.0p-53 * tot, acc = 0.0;
        j = k - 1;
        for (int i = 0; i < k; i++) {
            acc += q[i];
            if (u < acc) {
                j = i;
                break;
            }
        }
        factor = tot / q[j];
    }
    path_push(&K->path, W, factor, F->A.a, k);
    Frame *C = walker_frame(K, d + 1);
    F = K->frames[d];
    bs_zero(C->forced, W);
    make_removal(S, F, F->A.b + (size_t)j * W, C->forced, C);
    double v = walk_node(K, d + 1, rng);
    path_pop(&K->path);
    return v;
}

static void walker_init(Walker *K, Search *S, int exact) {
    memset(K, 0, sizeof(*K));
    K->S = S;
    K->exact_below = exact;
}
static void walker_free(Walker *K) {
    for (int i = 0; i < K->cap; i++) frame_free(K->frames[i]);
    free(K->frames);
    path_free(&K->path);
}

/* Strata: expand the lattice exactly (every class, every part) for `depth` class removals
 * below the root; circuits met on the way and strata whose nullity is at most `exact` are
 * summed exactly into S->fixed. Returns the number of strata. */
static void add_stratum(Search *S, const Frame *F, const Path *P) {
    const int W = WORDS(S);
    if (S->n_strata == S->cap_strata) {
        int nc = S->cap_strata ? 2 * S->cap_strata : 64;
        S->strata = (Stratum *)realloc(S->strata, sizeof(Stratum) * (size_t)nc);
        S->cap_strata = nc;
    }
    Stratum *t = &S->strata[S->n_strata++];
    t->p = (u64 *)xcalloc(W, sizeof(u64));
    bs_copy(t->p, F->p, W);
    t->r2c = (int *)xcalloc(S->n, sizeof(int));
    t->c2r = (int *)xcalloc(S->ncols, sizeof(int));
    memcpy(t->r2c, F->r2c, sizeof(int) * (size_t)S->n);
    memcpy(t->c2r, F->c2r, sizeof(int) * (size_t)S->ncols);
    t->plen = P->len;
    t->factor = (double *)xcalloc(P->len, sizeof(double));
    t->nk = (int *)xcalloc(P->len, sizeof(int));
    t->masks = (u64 *)xcalloc(P->mlen, sizeof(u64));
    if (P->len) {
        memcpy(t->factor, P->factor, sizeof(double) * (size_t)P->len);
        memcpy(t->nk, P->nk, sizeof(int) * (size_t)P->len);
    }
    if (P->mlen) memcpy(t->masks, P->masks, sizeof(u64) * (size_t)P->mlen);
}

static void strata_rec(Walker *K, int d, int depth, long long max_strata) {
    Search *S = K->S;
    const int W = WORDS(S);
    Frame *F = K->frames[d];
    analyse(S, F->p, F->r2c, F->c2r, NULL, &F->A);
    K->nodes++;
    if (F->A.kind == DEAD) return;
    if (F->A.kind == PARTS) {
        Frame *C = walker_frame(K, d + 1);
        F = K->frames[d];
        for (int i = 0; i < F->A.count; i++) {
            make_part(S, F, F->A.a + (size_t)i * W, 0, C);
            strata_rec(K, d + 1, depth, max_strata);
        }
        return;
    }
    int k = F->A.count;
    if (k == 1) {
        S->fixed += path_weight(&K->path, W, F->A.a);
        return;
    }
    u64 ff[W];
    for (int w = 0; w < W; w++) ff[w] = F->A.free_mask[w] & S->fault[w];
    if (K->exact_below > 0 && bs_popcount(ff, W) <= K->exact_below) {
        S->fixed += exact_below(K, F);
        return;
    }
    if (depth == 0 || S->n_strata + k > max_strata) {
        add_stratum(S, F, &K->path);
        return;
    }
    path_push(&K->path, W, 1.0, F->A.a, k);
    Frame *C = walker_frame(K, d + 1);
    for (int j = 0; j < k; j++) {
        F = K->frames[d];
        bs_zero(C->forced, W);
        /* the class list of F must survive the recursion: C is frame d + 1, F stays intact */
        make_removal(S, F, F->A.b + (size_t)j * W, C->forced, C);
        strata_rec(K, d + 1, depth - 1, max_strata);
    }
    path_pop(&K->path);
}

/* Public: build the strata; returns their number. */
int st_build(Search *S, int depth, int exact, long long max_strata) {
    free_strata(S);
    S->fixed = 0.0;
    Walker K;
    walker_init(&K, S, exact);
    Frame *F = walker_frame(&K, 0);
    bs_copy(F->p, S->all, S->W);
    memcpy(F->r2c, S->root_r2c, sizeof(int) * (size_t)S->n);
    memcpy(F->c2r, S->root_c2r, sizeof(int) * (size_t)S->ncols);
    strata_rec(&K, 0, depth, max_strata);
    S->nodes = K.nodes;
    walker_free(&K);
    return S->n_strata;
}

double st_fixed(const Search *S) { return S->fixed; }
long long st_build_nodes(const Search *S) { return S->nodes; }

/* Public: `count` walks below stratum s, choosing class j with probability proportional to
 * exp(-beta |c_j|) (beta = 0: uniformly); values into out; rng state updated; returns nodes. */
long long st_walks(Search *S, int s, int count, int exact, double beta, u64 *rng, double *out) {
    Stratum *t = &S->strata[s];
    const int W = WORDS(S);
    Walker K;
    walker_init(&K, S, exact);
    K.beta = beta;
    int off = 0;
    for (int l = 0; l < t->plen; l++) {
        path_push(&K.path, W, t->factor[l], t->masks + off, t->nk[l]);
        off += t->nk[l] * W;
    }
    for (int i = 0; i < count; i++) {
        Frame *F = walker_frame(&K, 0);
        bs_copy(F->p, t->p, W);
        memcpy(F->r2c, t->r2c, sizeof(int) * (size_t)S->n);
        memcpy(F->c2r, t->c2r, sizeof(int) * (size_t)S->ncols);
        out[i] = walk_node(&K, 0, rng);
    }
    long long nodes = K.nodes;
    walker_free(&K);
    return nodes;
}

/* ---------------------------------------------------------------- over-determined part M+
 * dm_new / dm_plus / dm_free: the rows of the over-determined part M+ of a subset of the
 * rows of one model, in mixed or integral causality, as fdi.diagnosability.overdetermined_rows
 * computes them (same definition, same result; it is the reference in the tests): a maximum
 * matching (greedy start, then one breadth-first augmenting search per free row), M+ as the
 * rows reached by alternating paths from the unmatched rows (Dulmage and Mendelsohn 1958);
 * for integral causality the loop of Frisk et al. (2012): M+ of the rows, then the
 * under-determined part of M+ with differentiation equations reaching their integrated
 * variable only, whose unknowns cannot be had without differentiating: rows holding one are
 * dropped, until none is left. Sensor placement asks this question thousands of times. */
typedef struct DM {
    int nr, nc;
    int *rptr, *ridx;   /* full incidence, row -> columns */
    int *rptr2, *ridx2; /* reduced incidence (integral causality) */
    int *cptr2, *cidx2; /* reduced incidence, column -> rows */
    int *r2c, *c2r, *cpar, *queue, *cols;
    int *seen_r, *seen_c, stamp_r, stamp_c;
    unsigned char *g, *bad;
} DM;

static int *dm_copy(const int *a, int n) {
    int *p = (int *)xcalloc((size_t)n, sizeof(int));
    if (n) memcpy(p, a, sizeof(int) * (size_t)n);
    return p;
}

void dm_free(DM *D) {
    if (!D) return;
    free(D->rptr); free(D->ridx); free(D->rptr2); free(D->ridx2); free(D->cptr2); free(D->cidx2);
    free(D->r2c); free(D->c2r); free(D->cpar); free(D->queue); free(D->cols);
    free(D->seen_r); free(D->seen_c); free(D->g); free(D->bad);
    free(D);
}

DM *dm_new(int nr, int nc, const int *rptr, const int *ridx, const int *rptr2, const int *ridx2) {
    DM *D = (DM *)xcalloc(1, sizeof(DM));
    int i, k;
    D->nr = nr;
    D->nc = nc;
    D->rptr = dm_copy(rptr, nr + 1);
    D->ridx = dm_copy(ridx, rptr[nr]);
    D->rptr2 = dm_copy(rptr2, nr + 1);
    D->ridx2 = dm_copy(ridx2, rptr2[nr]);
    D->cptr2 = (int *)xcalloc((size_t)nc + 1, sizeof(int));
    D->cidx2 = (int *)xcalloc((size_t)rptr2[nr], sizeof(int));
    for (k = 0; k < rptr2[nr]; k++) D->cptr2[ridx2[k] + 1]++;
    for (i = 0; i < nc; i++) D->cptr2[i + 1] += D->cptr2[i];
    {
        int *fill = dm_copy(D->cptr2, nc + 1);
        for (i = 0; i < nr; i++)
            for (k = rptr2[i]; k < rptr2[i + 1]; k++) D->cidx2[fill[ridx2[k]]++] = i;
        free(fill);
    }
    D->r2c = (int *)xcalloc((size_t)nr, sizeof(int));
    D->c2r = (int *)xcalloc((size_t)nc, sizeof(int));
    D->cpar = (int *)xcalloc((size_t)nc, sizeof(int));
    D->queue = (int *)xcalloc((size_t)(nr + nc) + 1, sizeof(int));
    D->cols = (int *)xcalloc((size_t)nc + 1, sizeof(int));
    D->seen_r = (int *)xcalloc((size_t)nr, sizeof(int));
    D->seen_c = (int *)xcalloc((size_t)nc, sizeof(int));
    D->g = (unsigned char *)xcalloc((size_t)nr, 1);
    D->bad = (unsigned char *)xcalloc((size_t)nc, 1);
    return D;
}

static inline int dm_new_stamp_r(DM *D) {
    if (++D->stamp_r == 0x7fffffff) { memset(D->seen_r, 0, sizeof(int) * (size_t)D->nr); D->stamp_r = 1; }
    return D->stamp_r;
}

static inline int dm_new_stamp_c(DM *D) {
    if (++D->stamp_c == 0x7fffffff) { memset(D->seen_c, 0, sizeof(int) * (size_t)D->nc); D->stamp_c = 1; }
    return D->stamp_c;
}

/* A maximum matching of the member rows (D->g) onto their columns of (ptr, idx). */
static void dm_match(DM *D, const int *ptr, const int *idx) {
    int nr = D->nr, i, k;
    for (i = 0; i < nr; i++) {
        if (!D->g[i]) continue;
        D->r2c[i] = -1;
        for (k = ptr[i]; k < ptr[i + 1]; k++) D->c2r[idx[k]] = -1;
    }
    for (i = 0; i < nr; i++) { /* greedy start */
        if (!D->g[i]) continue;
        for (k = ptr[i]; k < ptr[i + 1]; k++) {
            int c = idx[k];
            if (D->c2r[c] < 0) { D->c2r[c] = i; D->r2c[i] = c; break; }
        }
    }
    for (i = 0; i < nr; i++) { /* one breadth-first augmenting search per free row */
        int head = 0, tail = 0, sc, found = -1;
        if (!D->g[i] || D->r2c[i] >= 0) continue;
        sc = dm_new_stamp_c(D);
        D->queue[tail++] = i;
        while (head < tail && found < 0) {
            int r = D->queue[head++];
            for (k = ptr[r]; k < ptr[r + 1]; k++) {
                int c = idx[k];
                if (D->seen_c[c] == sc) continue;
                D->seen_c[c] = sc;
                D->cpar[c] = r;
                if (D->c2r[c] < 0) { found = c; break; }
                D->queue[tail++] = D->c2r[c];
            }
        }
        if (found >= 0) { /* flip the path back to the free row */
            int c = found;
            for (;;) {
                int r = D->cpar[c], prev = D->r2c[r];
                D->r2c[r] = c;
                D->c2r[c] = r;
                if (prev < 0) break;
                c = prev;
            }
        }
    }
}

/* M+ of the member rows on the full incidence: D->g becomes M+ (rows reached by alternating
 * paths from the free rows). Returns its number of rows. */
static int dm_plus_mixed(DM *D) {
    int nr = D->nr, i, k, top = 0, n = 0, sr, sc;
    dm_match(D, D->rptr, D->ridx);
    sr = dm_new_stamp_r(D);
    sc = dm_new_stamp_c(D);
    for (i = 0; i < nr; i++)
        if (D->g[i] && D->r2c[i] < 0) { D->seen_r[i] = sr; D->queue[top++] = i; }
    while (top) {
        int r = D->queue[--top];
        for (k = D->rptr[r]; k < D->rptr[r + 1]; k++) {
            int c = D->ridx[k], r2;
            if (D->seen_c[c] == sc) continue;
            D->seen_c[c] = sc;
            r2 = D->c2r[c];
            if (r2 >= 0 && D->seen_r[r2] != sr) { D->seen_r[r2] = sr; D->queue[top++] = r2; }
        }
    }
    for (i = 0; i < nr; i++) {
        D->g[i] = (unsigned char)(D->g[i] && D->seen_r[i] == sr);
        n += D->g[i];
    }
    return n;
}

/* in: rows (0/1 per row); causality 0 mixed, 1 integral, 2 strict (as 1, and an unknown that
 * no reduced edge of the rows reaches is bad as well); out: the rows of M+ (0/1). Returns the
 * number of rows of M+. */
int dm_plus(DM *D, const unsigned char *in, int causality, unsigned char *out) {
    int nr = D->nr, i, k, n;
    memcpy(D->g, in, (size_t)nr);
    for (;;) {
        int ncols = 0, top = 0, any_bad = 0, sr, sc;
        n = dm_plus_mixed(D);
        if (causality == 0 || n == 0) break;
        dm_match(D, D->rptr2, D->ridx2);
        for (i = 0; i < nr; i++) /* every unknown of the rows starts good */
            if (D->g[i])
                for (k = D->rptr[i]; k < D->rptr[i + 1]; k++) D->bad[D->ridx[k]] = 0;
        /* the unknowns of the reduced incidence of the rows */
        sc = dm_new_stamp_c(D);
        for (i = 0; i < nr; i++) {
            if (!D->g[i]) continue;
            for (k = D->rptr2[i]; k < D->rptr2[i + 1]; k++) {
                int c = D->ridx2[k];
                if (D->seen_c[c] == sc) continue;
                D->seen_c[c] = sc;
                D->cols[ncols++] = c;
            }
        }
        if (causality == 2) /* an unknown no reduced edge reaches can never be matched */
            for (i = 0; i < nr; i++)
                if (D->g[i])
                    for (k = D->rptr[i]; k < D->rptr[i + 1]; k++)
                        if (D->seen_c[D->ridx[k]] != sc) { D->bad[D->ridx[k]] = 1; any_bad = 1; }
        /* the under-determined part: alternating paths column -> row -> column from the free
         * columns of the reduced matching */
        sr = dm_new_stamp_r(D);
        sc = dm_new_stamp_c(D);
        for (k = 0; k < ncols; k++) {
            int c = D->cols[k];
            if (D->c2r[c] < 0) { D->seen_c[c] = sc; D->queue[top++] = c; }
        }
        while (top) {
            int c = D->queue[--top];
            for (k = D->cptr2[c]; k < D->cptr2[c + 1]; k++) {
                int r = D->cidx2[k], c2;
                if (!D->g[r] || D->seen_r[r] == sr) continue;
                D->seen_r[r] = sr;
                c2 = D->r2c[r];
                if (c2 >= 0 && D->seen_c[c2] != sc) { D->seen_c[c2] = sc; D->queue[top++] = c2; }
            }
        }
        for (k = 0; k < ncols; k++)
            if (D->seen_c[D->cols[k]] == sc) { D->bad[D->cols[k]] = 1; any_bad = 1; }
        if (!any_bad) break;
        for (i = 0; i < nr; i++) {
            if (!D->g[i]) continue;
            for (k = D->rptr[i]; k < D->rptr[i + 1]; k++)
                if (D->bad[D->ridx[k]]) { D->g[i] = 0; break; }
        }
    }
    memcpy(out, D->g, (size_t)nr);
    return n;
}
