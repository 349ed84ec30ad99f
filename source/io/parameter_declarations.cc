#include <deal.II/base/exceptions.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/parameter_declarations.h>

#include <cctype>
#include <map>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    std::string
    join(const std::vector<std::string> &sub_path, const std::string &name)
    {
      std::string path;
      for (const auto &s : sub_path)
        path += s + "/";
      return path + name;
    }

    /**
     * What a pattern allows, in words: the options of a Selection as
     * "a | b | c", else the pattern's own description on one line.
     */
    std::string
    describe(const Patterns::PatternBase &pattern)
    {
      if (dynamic_cast<const Patterns::Bool *>(&pattern) != nullptr)
        return "true | false";
      const std::string machine =
        pattern.description(Patterns::PatternBase::OutputStyle::Machine);
      // "[Selection a|b|c ]", the format Patterns::Selection::create reads
      // (a Patterns::Bool is a Selection too, described as "[Bool]")
      const std::string head = "[Selection ";
      if (dynamic_cast<const Patterns::Selection *>(&pattern) != nullptr &&
          machine.rfind(head, 0) == 0 && machine.size() >= head.size() + 2)
        {
          std::string options =
            machine.substr(head.size(), machine.size() - head.size() - 2);
          std::string out;
          for (const char c : options)
            out += (c == '|') ? std::string(" | ") : std::string(1, c);
          return out;
        }
      // "[Double LO...HI (inclusive)]", "[Integer range LO...HI
      // (inclusive)]": in words, without deal.II's MAX_DOUBLE and INT_MAX
      const bool is_double =
        dynamic_cast<const Patterns::Double *>(&pattern) != nullptr;
      const bool is_integer =
        dynamic_cast<const Patterns::Integer *>(&pattern) != nullptr;
      if (is_double || is_integer)
        {
          const auto  dots = machine.find("...");
          const auto  open = machine.rfind(' ', dots);
          const auto  end  = machine.find(' ', dots);
          std::string lo, hi;
          if (dots != std::string::npos && open != std::string::npos &&
              end != std::string::npos)
            {
              lo = machine.substr(open + 1, dots - open - 1);
              hi = machine.substr(dots + 3, end - dots - 3);
            }
          const bool no_lo =
            lo.empty() || lo == "-MAX_DOUBLE" || lo == "-2147483648";
          const bool no_hi =
            hi.empty() || hi == "MAX_DOUBLE" || hi == "2147483647";
          const std::string what = is_double ? "a finite number" : "an integer";
          if (no_lo && no_hi)
            return what;
          if (no_hi)
            return what + " >= " + lo;
          if (no_lo)
            return what + " <= " + hi;
          return what + " in [" + lo + ", " + hi + "]";
        }
      std::string out;
      for (const char c : machine)
        if (!std::isspace(static_cast<unsigned char>(c)))
          out += c;
        else if (!out.empty() && out.back() != ' ')
          out += ' ';
      return out;
    }
  } // namespace

  Range
  positive()
  {
    return {[](const double x) { return x > 0.; }, "a number > 0"};
  }

  Range
  non_negative()
  {
    return {[](const double x) { return x >= 0.; }, "a number >= 0"};
  }

  ParameterDeclarations::ParameterDeclarations(ParameterHandler &prm)
      : prm(prm)
  {
  }

  ParameterHandler &
  ParameterDeclarations::handler()
  {
    return prm;
  }

  ParameterDeclarations::Section::Section(ParameterDeclarations &declarations,
                                          const std::string     &name)
      : declarations(declarations)
      , sub_path{name}
  {
    declarations.prm.enter_subsection(name);
  }

  ParameterDeclarations::Section::Section(Section           &parent,
                                          const std::string &name)
      : declarations(parent.declarations)
      , sub_path(parent.sub_path)
  {
    sub_path.push_back(name);
    declarations.prm.enter_subsection(name);
  }

  ParameterDeclarations::Section::~Section()
  {
    declarations.prm.leave_subsection();
  }

  std::string
  ParameterDeclarations::Section::path(const std::string &name) const
  {
    return join(sub_path, name);
  }

  void
  ParameterDeclarations::declare(
    const std::vector<std::string>                 &sub_path,
    const std::string                              &name,
    const std::string                              &default_value,
    const std::string                              &documentation,
    const Patterns::PatternBase                    &pattern,
    const std::string                              &allowed,
    const std::function<void(const std::string &)> &store,
    std::function<bool()>                           in_range,
    const std::string                              &range)
  {
    const std::string path  = join(sub_path, name);
    auto              entry = entries.find(path);
    if (entry == entries.end())
      {
        prm.declare_entry(name, default_value, pattern, documentation);
        Entry e;
        e.sub_path      = sub_path;
        e.name          = name;
        e.default_value = default_value;
        e.pattern       = pattern.clone();
        e.allowed       = allowed.empty() ? describe(pattern) : allowed;
        // a number with a range: "a finite number > 0", not the pattern's
        // unbounded text (what nan or inf are refused with)
        if (allowed.empty() && !range.empty() &&
            dynamic_cast<const Patterns::Double *>(&pattern) != nullptr &&
            e.allowed == "a finite number")
          e.allowed = range.rfind("a number", 0) == 0 ?
                        "a finite number" + range.substr(8) :
                        "a finite number, " + range;
        e.range = range;
        entry   = entries.emplace(path, std::move(e)).first;
        order.push_back(path);
      }
    else
      // a second component binding the same entry (scenes sharing one)
      AssertThrow(entry->second.default_value == default_value &&
                    entry->second.pattern->description() ==
                      pattern.description() &&
                    entry->second.range == range,
                  ExcMessage("Parameter " + path +
                             " declared twice with different defaults, "
                             "patterns or ranges."));
    entry->second.owners.insert(current_owner);
    // sets the variable from the default now, and from every later value
    prm.add_action(name, store);
    if (in_range)
      entry->second.in_range.push_back(std::move(in_range));
  }

  void
  ParameterDeclarations::set(const std::string &path, const std::string &value)
  {
    const auto entry = entries.find(path);
    if (entry == entries.end())
      {
        // name the part of the path that does not exist
        std::vector<std::string> sub_path;
        std::string::size_type   start = 0, slash;
        while ((slash = path.find('/', start)) != std::string::npos)
          {
            sub_path.push_back(path.substr(start, slash - start));
            start = slash + 1;
          }
        std::string sections;
        for (const auto &sub : sub_path)
          sections += (sections.empty() ? "" : "/") + sub;
        std::string allowed;
        if (sub_path.empty())
          allowed = "a full path \"Subsection/Name\"";
        else if (prm.subsection_path_exists(sub_path))
          allowed = "a parameter declared in subsection " + sections;
        else
          allowed = "a declared \"Subsection/Name\" (there is no "
                    "subsection " +
                    sections + ")";
        throw InputError(path, value, allowed + " (see --print-parameters)");
      }
    const Entry &e = entry->second;
    if (!e.pattern->match(value))
      throw InputError(path, value, e.allowed);
    for (const auto &s : e.sub_path)
      prm.enter_subsection(s);
    try
      {
        prm.set(e.name, value);
      }
    catch (...)
      {
        for (unsigned int i = 0; i < e.sub_path.size(); ++i)
          prm.leave_subsection();
        throw;
      }
    for (unsigned int i = 0; i < e.sub_path.size(); ++i)
      prm.leave_subsection();
  }

  namespace
  {
    std::string
    trimmed(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r");
      return s.substr(b, e - b + 1);
    }

    /**
     * A parameter set twice in one file is refused (issue 24): deal.II
     * keeps the last value silently, which hides a mistake. The scan
     * follows deal.II's syntax: "subsection NAME" ... "end", "set NAME =
     * VALUE", '#' comments, '\' continuations.
     */
    void
    refuse_duplicates(const std::string &text, const std::string &source)
    {
      std::istringstream                  in(text);
      std::string                         raw, line;
      std::vector<std::string>            sections;
      std::map<std::string, unsigned int> seen; // path -> line number
      unsigned int                        number = 0, first = 0;
      while (std::getline(in, raw))
        {
          ++number;
          if (line.empty())
            first = number;
          line += raw;
          // a continued line: its text without the backslash, then the next
          if (!trimmed(line).empty() && trimmed(line).back() == '\\')
            {
              line = trimmed(line);
              line.pop_back();
              line += ' ';
              continue;
            }
          std::string l = line;
          line.clear();
          if (const auto hash = l.find('#'); hash != std::string::npos)
            l = l.substr(0, hash);
          l = trimmed(l);
          if (l.rfind("subsection", 0) == 0 && l.size() > 10 &&
              std::isspace(static_cast<unsigned char>(l[10])))
            sections.push_back(trimmed(l.substr(10)));
          else if (l == "end")
            {
              if (!sections.empty())
                sections.pop_back();
            }
          else if (l.rfind("set", 0) == 0 && l.size() > 3 &&
                   std::isspace(static_cast<unsigned char>(l[3])))
            {
              const auto eq = l.find('=');
              if (eq == std::string::npos)
                continue; // deal.II's parser refuses it
              const std::string path =
                join(sections, trimmed(l.substr(3, eq - 3)));
              const auto [it, inserted] = seen.emplace(path, first);
              if (!inserted)
                throw InputError(path,
                                 trimmed(l.substr(eq + 1)),
                                 "one value per parameter in a file: " +
                                   source + " sets it on line " +
                                   std::to_string(it->second) +
                                   " and again on line " +
                                   std::to_string(first) +
                                   " (deal.II would keep the last silently; "
                                   "use --set to override a file)");
            }
        }
    }
  } // namespace

  void
  ParameterDeclarations::parse_input(std::istream      &in,
                                     const std::string &source)
  {
    {
      std::ostringstream text;
      text << in.rdbuf();
      refuse_duplicates(text.str(), source);
      in.clear();
      in.seekg(0);
    }
    // the same entries with any value allowed: deal.II reads the file
    // (syntax, unknown entries) ...
    ParameterHandler shadow;
    for (const auto &path : order)
      {
        const Entry &e = entries.at(path);
        for (const auto &s : e.sub_path)
          shadow.enter_subsection(s);
        shadow.declare_entry(e.name, e.default_value, Patterns::Anything());
        for (unsigned int i = 0; i < e.sub_path.size(); ++i)
          shadow.leave_subsection();
      }
    try
      {
        shadow.parse_input(in, source);
      }
    catch (const ExceptionBase &e)
      {
        throw InputError("(in " + source + ")",
                         one_line_message(e.what()),
                         "the parameters and values listed by "
                         "alesph --print-parameters");
      }
    // ... and each value given goes through set(), which checks it
    for (const auto &path : order)
      {
        const Entry      &e     = entries.at(path);
        const std::string value = shadow.get(e.sub_path, e.name);
        if (value != e.default_value)
          set(path, value);
      }
  }

  void
  ParameterDeclarations::check() const
  {
    for (const auto &path : order)
      {
        const Entry &e = entries.at(path);
        for (const auto &in_range : e.in_range)
          if (!in_range())
            throw InputError(path, prm.get(e.sub_path, e.name), e.range);
      }
  }

  std::map<std::string, std::string>
  ParameterDeclarations::values() const
  {
    std::map<std::string, std::string> v;
    for (const auto &e : entries)
      v[e.first] = prm.get(e.second.sub_path, e.second.name);
    return v;
  }

  std::vector<std::string>
  ParameterDeclarations::changed() const
  {
    std::vector<std::string> paths;
    for (const auto &path : order)
      {
        const Entry &e = entries.at(path);
        if (prm.get(e.sub_path, e.name) != e.default_value)
          paths.push_back(path);
      }
    return paths;
  }

  void
  ParameterDeclarations::set_owner(const std::string &owner)
  {
    current_owner = owner;
  }

  std::set<std::string>
  ParameterDeclarations::owners(const std::string &path) const
  {
    const auto entry = entries.find(path);
    return entry == entries.end() ? std::set<std::string>() :
                                    entry->second.owners;
  }

  std::string
  ParameterDeclarations::default_value(const std::string &path) const
  {
    const auto entry = entries.find(path);
    return entry == entries.end() ? std::string() : entry->second.default_value;
  }

  std::string
  ParameterDeclarations::allowed(const std::string &path) const
  {
    const auto entry = entries.find(path);
    return entry == entries.end() ? std::string() : entry->second.allowed;
  }
} // namespace alesph
