# Statistics of one generation of an evolution run.
uint32 generation
float64 best_fitness
float64 mean_fitness
float64 std_fitness
uint64 evaluations
float64 elapsed                   # s since the run started
string best_genome_sha256
