// covey: the command-line program. Thin over the library: parse, dispatch, map errors to exit codes.
#include <exception>
#include <iostream>

#include "apps/covey/commands.h"
#include "covey/core/blas_check.h"
#include "covey/core/error.h"
#ifdef COVEY_WITH_TORCH
#include "covey/train/process_setup.h"
#endif

int main(int argc, char** argv) {
  covey::warn_if_blas_is_slow();
#ifdef COVEY_WITH_TORCH
  covey::train::configure_process();  // before any tensor exists
#endif
  CLI::App app{"covey: cooperative multi-agent reinforcement learning for vehicle teams"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");
  covey::cli::add_envs_command(app);
  covey::cli::add_rollout_command(app);
  covey::cli::add_replay_command(app);
  covey::cli::add_bench_command(app);
#ifdef COVEY_WITH_TORCH
  covey::cli::add_train_command(app);
  covey::cli::add_eval_command(app);
  covey::cli::add_algos_command(app);
  covey::cli::add_compare_command(app);
  covey::cli::add_report_command(app);
  covey::cli::add_render_command(app);
  covey::cli::add_export_command(app);
  covey::cli::add_robustness_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and usage
    return 2;
  } catch (const covey::InputError& e) {
    std::cerr << "covey: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "covey: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
