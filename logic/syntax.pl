:- module(domain_syntax, [read_domain_term/3]).

/** <module> The operator table of domain files

Domain files are read with the standard operators minus the prefix
operators of Prolog directives, so that atoms such as `table` (a prefix
operator of SWI-Prolog's tabling) or `dynamic` are plain constants in
domains: `pos(B) = table ; ...` reads as it looks.
*/

:- op(0, fx, domain_syntax:table).
:- op(0, fx, domain_syntax:dynamic).
:- op(0, fx, domain_syntax:discontiguous).
:- op(0, fx, domain_syntax:initialization).
:- op(0, fx, domain_syntax:meta_predicate).
:- op(0, fx, domain_syntax:module_transparent).
:- op(0, fx, domain_syntax:multifile).
:- op(0, fx, domain_syntax:public).
:- op(0, fx, domain_syntax:thread_local).
:- op(0, fx, domain_syntax:volatile).

%! read_domain_term(+Text, -Term, +Options) is det.
%  Term is read from the string Text with the domain operator table; Text
%  holds that one term and nothing else ("t. halt" is an error, not t).
read_domain_term(Text, Term, Options) :-
    split_string(Text, "", " \t\n\r", [Trimmed]),
    (   sub_string(Trimmed, B, 1, 0, "."), B > 0     % "t." as well as "t"
    ->  sub_string(Trimmed, 0, B, 1, Body)
    ;   Body = Trimmed
    ),
    string_concat(Body, " .", Closed),
    catch(setup_call_cleanup(
              open_string(Closed, In),
              ( read_term(In, Term, [module(domain_syntax), syntax_errors(error)|Options]),
                read_term(In, Rest, [module(domain_syntax), syntax_errors(error)]) ),
              close(In)),
          error(syntax_error(M), stream(_, _, _, At)),
          throw(error(syntax_error(M), string(Closed, At)))),   % (the text, not a stream)
    (   Term == end_of_file
    ->  throw(error(syntax_error(no_term), string(Closed, 0)))
    ;   Rest == end_of_file
    ->  true
    ;   throw(error(syntax_error('more than one term (tasks in sequence are written t1, t2)'),
                    string(Closed, 0)))
    ).
