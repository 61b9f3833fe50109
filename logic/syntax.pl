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
%  Term is read from the string Text with the domain operator table.
read_domain_term(Text, Term, Options) :-
    term_string(Term, Text, [module(domain_syntax)|Options]).
