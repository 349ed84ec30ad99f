#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <functional>
#include <istream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace alesph
{
  /**
   * A range check on a number beyond what its deal.II pattern says (an open
   * bound, say): the test and the words that name what is allowed.
   */
  struct Range
  {
    std::function<bool(double)> contains;
    std::string                 allowed;
  };

  /** x > 0 */
  Range
  positive();
  /** x >= 0 */
  Range
  non_negative();

  /**
   * Where alesph's parameters are declared: a dealii::ParameterHandler plus,
   * for every entry, its full path "Subsection/Name", its pattern, the words
   * that say what is allowed and an optional range check.
   *
   * Each entry is declared once, with add(): its default (as text, the way
   * it is printed by --print-parameters), its documentation with the unit,
   * its pattern, and the variable it is bound to. The ParameterHandler sets
   * that variable from the default at once, and again whenever the entry is
   * read from a parameter file or set(). Every error in the input becomes an
   * InputError naming the parameter (full path), the value and what is
   * allowed.
   *
   * The variables must outlive the parsing (parse_parameters() keeps both
   * together).
   */
  class ParameterDeclarations
  {
  public:
    explicit ParameterDeclarations(dealii::ParameterHandler &prm);

    /**
     * Enter a subsection for as long as this object lives (nested sections
     * give nested paths). Declarations of the same entry by two components
     * (two scenes sharing a parameter) bind both variables; they must agree
     * on default and pattern.
     */
    class Section
    {
    public:
      Section(ParameterDeclarations &declarations, const std::string &name);
      Section(Section &parent, const std::string &name);
      ~Section();
      Section(const Section &) = delete;
      Section &
      operator=(const Section &) = delete;

      /**
       * Declare entry @p name bound to @p variable. Enumerations use a
       * dealii::Patterns::Selection, so deal.II validates them; @p range adds
       * a check run by ParameterDeclarations::check().
       */
      template <typename T>
      void
      add(const std::string                   &name,
          T                                   &variable,
          const std::string                   &default_value,
          const std::string                   &documentation,
          const dealii::Patterns::PatternBase &pattern =
            *dealii::Patterns::Tools::Convert<T>::to_pattern(),
          const Range       &range   = Range(),
          const std::string &allowed = "");

      /** Full path "Subsection/.../name" of an entry of this section. */
      std::string
      path(const std::string &name) const;

    private:
      ParameterDeclarations   &declarations;
      std::vector<std::string> sub_path;
    };

    /**
     * Set the entry at @p path ("Subsection/Name") to @p value, as the
     * --set option does: InputError if no such entry is declared or the value
     * does not match its pattern.
     */
    void
    set(const std::string &path, const std::string &value);

    /**
     * Read a parameter file from @p in (@p source names it in messages):
     * deal.II parses it, each value is then set() as with --set, so that
     * a value that does not match its pattern is an InputError naming the
     * entry's full path.
     */
    void
    parse_input(std::istream &in, const std::string &source);

    /** Run the range checks: InputError for the first value out of range. */
    void
    check() const;

    /** Every entry's current value as text, by full path. */
    std::map<std::string, std::string>
    values() const;

    /** The entries whose value differs from their default (as text), by
     * full path, in declaration order. */
    std::vector<std::string>
    changed() const;

    /** Entries declared from now on belong to @p owner ("" for the core;
     * "scene:NAME" while scene NAME declares its own): what reads them,
     * for the warning about unused parameters. */
    void
    set_owner(const std::string &owner);

    /** The owners of entry @p path (several when scenes share it). */
    std::set<std::string>
    owners(const std::string &path) const;

    /** The default of entry @p path, as declared (empty if none). */
    std::string
    default_value(const std::string &path) const;

    /** Words saying what entry @p path allows. */
    std::string
    allowed(const std::string &path) const;

    dealii::ParameterHandler &
    handler();

  private:
    struct Entry
    {
      std::vector<std::string>                       sub_path;
      std::string                                    name;
      std::string                                    default_value;
      std::unique_ptr<dealii::Patterns::PatternBase> pattern;
      std::string                                    allowed;
      /** One per bound variable; true when it is in range. */
      std::vector<std::function<bool()>> in_range;
      std::string                        range;
      std::set<std::string>              owners;
    };

    void
    declare(const std::vector<std::string>                 &sub_path,
            const std::string                              &name,
            const std::string                              &default_value,
            const std::string                              &documentation,
            const dealii::Patterns::PatternBase            &pattern,
            const std::string                              &allowed,
            const std::function<void(const std::string &)> &store,
            std::function<bool()>                           in_range,
            const std::string                              &range);

    dealii::ParameterHandler    &prm;
    std::map<std::string, Entry> entries;
    /** Declaration order, for check(). */
    std::vector<std::string> order;
    std::string              current_owner;
  };


  template <typename T>
  void
  ParameterDeclarations::Section::add(
    const std::string                   &name,
    T                                   &variable,
    const std::string                   &default_value,
    const std::string                   &documentation,
    const dealii::Patterns::PatternBase &pattern,
    const Range                         &range,
    const std::string                   &allowed)
  {
    std::shared_ptr<const dealii::Patterns::PatternBase> p = pattern.clone();
    const auto store = [&variable, p](const std::string &value) {
      variable = dealii::Patterns::Tools::Convert<T>::to_value(value, *p);
    };
    std::function<bool()> in_range;
    if constexpr (std::is_arithmetic_v<T>)
      if (range.contains)
        in_range = [&variable, test = range.contains]() {
          return test(static_cast<double>(variable));
        };
    declarations.declare(sub_path,
                         name,
                         default_value,
                         documentation,
                         pattern,
                         allowed,
                         store,
                         in_range,
                         range.allowed);
  }
} // namespace alesph
