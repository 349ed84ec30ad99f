#include <deal.II/base/mpi.h>

#include <alesph/solver/application.h>

#include <iostream>

int
main(int argc, char **argv)
{
  try
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const std::vector<std::string>           args(argv + 1, argv + argc);
      return alesph::run_application(args,
                                     MPI_COMM_WORLD,
                                     std::cout,
                                     std::cerr);
    }
  catch (const std::exception &e)
    {
      std::cerr << "alesph: error: " << e.what() << std::endl;
      return 1;
    }
}
