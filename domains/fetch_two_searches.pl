% fetch.pl plus a second method for search: look with the camera of the
% ceiling (a command that needs no sensor on the robot), so that a Retry
% of search(r1, c2) after a sensor failure finds another candidate.
include('fetch.pl').

state_var(camera(location), [working, broken], working).
action(camera_scan(L), [camera(L) = working], []).
sense(camera_scan(L), pos(C), [pos(C) = L]).

method(m_search_camera(R, C), search(R, C),
       [pos(C) = unknown],
       [ while(some(L, [isa(L, location), pos(C) = unknown, \+ scanned(L)]),
               [ camera_scan(L), scanned(L) := t ]),
         if(pos(C) \= unknown,
            [ move_to(R, pos(C)), take(R, C, pos(C)) ],
            [fail]) ]).
state_var(scanned(location), boolean, f).
