/* cdsr-match: matches two case files with the SME library and prints the
 * mappings, for debugging transfers by hand. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sme.h"

#define MAX_CONSTRAINTS 256

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-match BASE TARGET [options]\n"
            "Matches case BASE against case TARGET (the case notation of DESIGN.md) with the\n"
            "Structure-Mapping Engine and prints each mapping: score, correspondences and\n"
            "candidate inferences.\n"
            "  --json                 print JSON instead of text\n"
            "  -n, --mappings N       at most N mappings (default 3)\n"
            "  --cutoff X             keep mappings scoring at least X x the best (default 0.8)\n"
            "  --must-map ENTITY      base entity that must be in every mapping (repeatable)\n"
            "  --try-map ENTITY       base entity the merge tries to map as it does a must-map one,\n"
            "                         keeping mappings that leave it out (repeatable)\n"
            "  --infer-only FUNCTOR   candidate inferences only of base facts with this functor\n"
            "  --require B=T          required correspondence of base item B and target item T\n"
            "  --exclude B=T          excluded correspondence (repeatable)\n"
            "  --no-strengths         ignore fact strengths in scores\n"
            "  --trickle-down X       trickle-down factor (default 8)\n"
            "  --same-functor X       local score of identical functors (default 0.0005)\n"
            "  --same-function X      local score of non-identical functions (default 0.0002)\n"
            "  --max-score X          cap on one match hypothesis's score (default 0: none)\n"
            "  --no-function-matches  never match non-identical functions\n"
            "  --no-attributes        never match attributes (SME's analogy rules)\n"
            "  --vocab FILE           functor declarations (relation NAME ARITY, function NAME ARITY,\n"
            "                         attribute NAME, declarations-required)\n"
            "  --declarations-required  every functor must be declared\n"
            "  --stats                print match hypotheses and kernels on stderr\n"
            "  -h, --help             this text\n"
            "Up to %d constraints of each kind.\n"
            "Exit status: 0 matched (even with no mapping), 1 a case or constraint is wrong\n"
            "or the match failed, 2 bad usage.\n",
            MAX_CONSTRAINTS);
}

static int split_pair(char *s, cdsr_sme_pair_t *p)
{
    /* B=T, where B or T may be an expression containing '=' only inside
     * parentheses: split at the first '=' at depth 0 */
    int depth = 0;
    for (char *c = s; *c; c++) {
        if (*c == '(')
            depth++;
        else if (*c == ')')
            depth--;
        else if (*c == '=' && depth == 0) {
            *c = '\0';
            p->base = s;
            p->target = c + 1;
            return *s && c[1] ? 0 : -1;
        }
    }
    return -1;
}

static int number(const char *s, double *out)
{
    char *end = NULL;
    *out = strtod(s, &end);
    return end != s && *end == '\0' ? 0 : -1;
}

int main(int argc, char **argv)
{
    const char *files[2] = {NULL, NULL};
    int nfiles = 0;
    bool json = false, stats = false, required_decls = false;
    const char *vocab_path = NULL;
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    static const char *must[MAX_CONSTRAINTS], *try[MAX_CONSTRAINTS];
    static cdsr_sme_pair_t req[MAX_CONSTRAINTS], exc[MAX_CONSTRAINTS];
    int nmust = 0, ntry = 0, nreq = 0, nexc = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_next = i + 1 < argc;
        double v;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = true;
        } else if (strcmp(a, "--stats") == 0) {
            stats = true;
        } else if (strcmp(a, "--no-strengths") == 0) {
            o.use_strengths = false;
        } else if (strcmp(a, "--no-function-matches") == 0) {
            o.match_functions = false;
        } else if (strcmp(a, "--no-attributes") == 0) {
            o.match_attributes = false;
        } else if (strcmp(a, "--declarations-required") == 0) {
            required_decls = true;
        } else if ((strcmp(a, "-n") == 0 || strcmp(a, "--mappings") == 0) && has_next) {
            char *end = NULL;
            long n = strtol(argv[++i], &end, 10);
            if (*end || n < 1 || n > CDSR_SME_MAX_MAPPINGS) {
                fprintf(stderr, "cdsr-match: --mappings takes 1..%d\n", CDSR_SME_MAX_MAPPINGS);
                return 2;
            }
            o.max_mappings = (int)n;
        } else if (strcmp(a, "--cutoff") == 0 && has_next) {
            if (number(argv[++i], &v) != 0) {
                fprintf(stderr, "cdsr-match: --cutoff takes a number\n");
                return 2;
            }
            o.cutoff = v;
        } else if (strcmp(a, "--trickle-down") == 0 && has_next) {
            if (number(argv[++i], &v) != 0) {
                fprintf(stderr, "cdsr-match: --trickle-down takes a number\n");
                return 2;
            }
            o.trickle_down = v;
        } else if (strcmp(a, "--same-functor") == 0 && has_next) {
            if (number(argv[++i], &v) != 0) {
                fprintf(stderr, "cdsr-match: --same-functor takes a number\n");
                return 2;
            }
            o.same_functor = v;
        } else if (strcmp(a, "--same-function") == 0 && has_next) {
            if (number(argv[++i], &v) != 0) {
                fprintf(stderr, "cdsr-match: --same-function takes a number\n");
                return 2;
            }
            o.same_function = v;
        } else if (strcmp(a, "--max-score") == 0 && has_next) {
            if (number(argv[++i], &v) != 0) {
                fprintf(stderr, "cdsr-match: --max-score takes a number\n");
                return 2;
            }
            o.max_score = v;
        } else if (strcmp(a, "--vocab") == 0 && has_next) {
            vocab_path = argv[++i];
        } else if ((strcmp(a, "--must-map") == 0 || strcmp(a, "--try-map") == 0) && has_next) {
            bool hard = a[2] == 'm';
            if ((hard ? nmust : ntry) >= MAX_CONSTRAINTS) {
                fprintf(stderr, "cdsr-match: more than %d %s\n", MAX_CONSTRAINTS, a);
                return 2;
            }
            if (hard)
                must[nmust++] = argv[++i];
            else
                try[ntry++] = argv[++i];
        } else if (strcmp(a, "--infer-only") == 0 && has_next) {
            o.infer_only = argv[++i];
        } else if ((strcmp(a, "--require") == 0 || strcmp(a, "--exclude") == 0) && has_next) {
            bool r = a[2] == 'r';
            if ((r ? nreq : nexc) >= MAX_CONSTRAINTS) {
                fprintf(stderr, "cdsr-match: more than %d %s\n", MAX_CONSTRAINTS, a);
                return 2;
            }
            cdsr_sme_pair_t *p = r ? &req[nreq++] : &exc[nexc++];
            if (split_pair(argv[++i], p) != 0) {
                fprintf(stderr, "cdsr-match: %s takes BASE=TARGET\n", a);
                return 2;
            }
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "cdsr-match: unknown or incomplete option %s (try --help)\n", a);
            return 2;
        } else if (nfiles < 2) {
            files[nfiles++] = a;
        } else {
            fprintf(stderr, "cdsr-match: more than two case files\n");
            return 2;
        }
    }
    if (nfiles != 2) {
        usage(stderr);
        return 2;
    }
    o.must_map = must;
    o.nmust_map = nmust;
    o.try_map = try;
    o.ntry_map = ntry;
    o.required = req;
    o.nrequired = nreq;
    o.excluded = exc;
    o.nexcluded = nexc;
    char err[CDSR_SME_ERROR_MAX] = "";
    cdsr_sme_vocab_t *vocab = cdsr_sme_vocab_new();
    if (!vocab) {
        fprintf(stderr, "cdsr-match: out of memory\n");
        return 1;
    }
    cdsr_sme_vocab_require_declarations(vocab, required_decls);
    if (vocab_path && cdsr_sme_vocab_load(vocab, vocab_path, err) != 0) {
        fprintf(stderr, "cdsr-match: %s\n", err);
        cdsr_sme_vocab_free(vocab);
        return 1;
    }
    cdsr_sme_case_t *base = NULL, *target = NULL;
    cdsr_sme_result_t *r = NULL;
    int rc = cdsr_sme_case_load(files[0], vocab, &base, err);
    if (rc == 0)
        rc = cdsr_sme_case_load(files[1], vocab, &target, err);
    if (rc == 0)
        rc = cdsr_sme_match(base, target, &o, &r, err);
    if (rc == 0) {
        if (stats) {
            cdsr_sme_stats_t s;
            cdsr_sme_result_stats(r, &s);
            fprintf(stderr, "match hypotheses %ld, root MHs %ld, kernels %ld\n", s.mhs, s.root_mhs, s.kernels);
        }
        rc = json ? cdsr_sme_result_print_json(r, stdout) : cdsr_sme_result_print(r, stdout);
        if (rc != 0)
            snprintf(err, sizeof err, "write error");
    }
    if (rc != 0)
        fprintf(stderr, "cdsr-match: %s\n", err);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(base);
    cdsr_sme_case_free(target);
    cdsr_sme_vocab_free(vocab);
    return rc == 0 ? 0 : 1;
}
